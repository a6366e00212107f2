# A camera rotation of determinant -1 (its x axis flipped): orthonormal, but a mirror, not a rotation.
name: reflected_rotation
generator: {name: box, scale: 0.1}
images:
  - name: front
    camera:
      size: 32
      intrinsics: [16, 16, 16, 16]
      rotation: [-1, 0, 0, 0, 0, -1, 0, 1, 0]
      center: [0, -3, 0.5]
