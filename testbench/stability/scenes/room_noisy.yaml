# The reading room with range-finder noise on depth: Gaussian, 5 cm standard deviation.
name: room_noisy
generator: {name: room, noise: 0.05, scale: 0.5}
