# A camera whose eye is not a number.
name: nan_camera
generator: {name: box, scale: 0.1}
images:
  - name: front
    camera: {size: [32, 32], fov: 90 deg, eye: [.nan, -3, 0.5], target: [0, 0, 0.5]}
