# An ablation behind the efficiency table's selected tiles and n (subsamples a sample): where the
# reference images are. Our town has panoramas at every street crossing (40 m apart, on two levels
# 8 m apart), a cell between each 8; the paper's Eurotown shows its grid (Color Figure 1) but gives
# no spacing. Here the panoramas are also at every other crossing (cells of 2 x 2 blocks, 80 m
# across), 8 m and 16 m apart in height. Reference images farther from the view sample what it sees
# more coarsely: each sample covers more desired pixels (n rises) and each tile more of the screen
# (fewer tiles). The town along typ at VGA in vfc and oc, the reference images at the output's rate.
# Sized to run here in seconds: a quarter of the rate and the first 4 frames.
name: cells
base: ../warpengine.yaml
set:
  scene.name: town
  scene.scale: 0.25
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  host.mode: [vfc, oc]
zip:
  - scene.options.cell_blocks: [1, 2, 2]
    scene.options.cell_height: [8, 8, 16]
full:                  # the full rate, the whole typ path (as the efficiency table)
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
