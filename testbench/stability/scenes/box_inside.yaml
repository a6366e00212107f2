# The box, with the camera flying from near the reference camera into the box's near corner: it ends
# inside the frustum of the tiles it looks at, close to their samples (magnified, hither-clipped).
name: box_inside
generator: {name: box}
images:
  - name: ref
    camera: {size: [128, 128], fov: 90 deg, eye: [2.5, -4, 2], target: [0, 0, 0], up: [0, 0, 1]}
cells:
  - {name: all, min: [-10, -10, -10], max: [10, 10, 10], images: [ref]}
paths:
  - name: typ
    keyframes:
      - {t: 0 s, eye: [1.75, -2.8, 1.4], target: [0, 0, 0]}
      - {t: 0.1 s, eye: [0.7, -1.12, 0.56], target: [-1.75, 2.8, -1.4]}
