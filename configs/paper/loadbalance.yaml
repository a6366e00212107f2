# Section 3.3's load-balance table: busiest / least busy node by tiles and by warp-array time, and
# the sustained frame rate (1 / the busiest warp array in the worst frame), for the three scenes,
# vfc and oc, on 4, 9, 16, 24, 30 and 32 nodes at VGA (6x4 = 24 regions: past 24 nodes some idle).
# Counts detail: n is measured, as the paper's cycle model needs. Static interleaved allocation.
# Sized to run here in minutes: scene.scale 0.5 and the first 8 frames (the paper: whole paths).
name: loadbalance
base: ../warpengine.yaml
set:
  scene.scale: 0.5
  sim.frames: 8
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  scene.name: [town, helicopter, room]
  host.mode: [vfc, oc]
  nodes: [4, 9, 16, 24, 30, 32]
full:
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
