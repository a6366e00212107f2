# A camera with two eyes: one of the two would be taken silently.
name: duplicate_key
generator: {name: box, scale: 0.1}
images:
  - name: front
    camera:
      size: 32
      fov: 90 deg
      eye: [0, -3, 0]
      eye: [0, 3, 0]
      target: [0, 0, 0]
