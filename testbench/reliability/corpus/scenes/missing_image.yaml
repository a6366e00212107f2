# An image file that is not there.
name: missing_image
output: {resolution: 64x48}
images:
  - name: a
    file: nowhere.exr
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [0, 0, 0], target: [0, 1, 0]}
      - {t: 1 s, eye: [0.1, 0, 0], target: [0.1, 1, 0]}
