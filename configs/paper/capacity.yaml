# An ablation, not a table of the paper's: the tile cache's capacity against the host's tiles a
# frame, the town along typ in vfc mode at the three resolutions on 4 nodes, so the report can say by
# measurement how much of appendix 2's host traffic comes from caches too small for the frame's
# tiles (the default 256 Mbit chip holds 16 Ktiles of 2 KB; the paper assumes the working set fits).
# Sized to run here in minutes: scene.scale 0.25 and the first 30 frames.
name: capacity
base: ../warpengine.yaml
set:
  scene.name: town
  scene.path: typ
  host.mode: vfc
  sim.frames: 30
  sim.fidelity: analytic
  sim.detail: predicted
  sim.trace: false
zip:
  - {output.resolution: [VGA, XVGA, HDTV], scene.scale: [0.25, 0.25, 0.25]}
axes:
  tile_cache.capacity: [256 Mbit, 1 Gbit, 4 Gbit]
full:                  # reference images at the output's rate, the whole path
  scene.scale: [1, 1.7778, 2.7778]
  sim.frames: 0
run_args: [--no-truth]
