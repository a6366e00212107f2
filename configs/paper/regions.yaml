# Region size (section 3.3's closing remark): 128x128, 128x64 and 64x64 regions on the town at VGA
# in vfc mode, on 4 and 24 nodes: overlap factor, load imbalance, sustained fps, and image quality
# against the ray-cast ground truth (image detail), for the fps-against-PSNR chart.
# Sized to run here in minutes: scene.scale 0.5 and the first 4 frames.
name: regions
base: ../warpengine.yaml
set:
  scene.name: town
  scene.scale: 0.5
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: image
  sim.trace: false
zip:
  - region.width: [128, 128, 64]
    region.height: [128, 64, 64]
axes:
  nodes: [4, 24]
  host.mode: [vfc, vfcts]
full:                  # full sampling rate; 4 frames, each ray cast for its ground truth
  scene.scale: 1
