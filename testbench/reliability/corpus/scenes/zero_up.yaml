# A camera whose up direction is the zero vector: no up at all.
name: zero_up
generator: {name: box, scale: 0.1}
images:
  - name: front
    camera: {size: 32, fov: 90 deg, eye: [0, -3, 0.5], target: [0, 0, 0.5], up: [0, 0, 0]}
