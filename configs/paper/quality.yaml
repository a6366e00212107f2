# The architecture's speed against image quality (chart 2 of the report, with regions.yaml): what
# changes the image, the reference images' sampling rate (scene.scale) and the reconstruction
# (forward rasterization with subsample offsets, or the one-location splat baseline), against the
# modeled fps, for vfc and vfcts on the town at VGA, 4 nodes, PSNR against the ray-cast truth.
# Sized to run here in minutes: the first 4 frames, scene.scale 0.25 and 0.5 (the paper's is 1).
name: quality
base: ../warpengine.yaml
set:
  scene.name: town
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: image
  sim.trace: false
axes:
  scene.scale: [0.25, 0.5]
  reconstruction.method: [forward, splat]
  host.mode: [vfc, vfcts]
full:                  # the paper's sampling rate (1) beside half of it; 4 frames
  scene.scale: [0.5, 1]
