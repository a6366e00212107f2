# A camera rotation whose rows are not orthonormal (the last one too long and not at right angles).
name: skewed_rotation
generator: {name: box, scale: 0.1}
images:
  - name: front
    camera:
      size: 32
      intrinsics: [16, 16, 16, 16]
      rotation: [1, 0, 0, 0, 0, -1, 0, 1, 0.5]
      center: [0, -3, 0.5]
