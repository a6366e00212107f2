# The reading room with range-finder noise on depth: Gaussian, 5 cm standard deviation. Sampled at
# the config's scene.scale (the test runs it and the clean room at 0.5).
name: room_noisy
generator: {name: room, noise: 0.05}
