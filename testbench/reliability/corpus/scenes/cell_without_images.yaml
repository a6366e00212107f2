# A cell that names no images: a camera inside it would render nothing.
name: cell_without_images
generator: {name: box, scale: 0.1}
images:
  - name: front
    camera: {size: [32, 32], fov: 90 deg, eye: [0, -3, 0.5], target: [0, 0, 0.5]}
cells:
  - {name: a, min: [-1, -4, 0], max: [1, -2, 1], images: []}
