# Region-to-node allocation against node count: static interleaving, greedy every frame (the hottest
# region to the least busy node) and quasi-static (regions move only past host.imbalance_bound), on
# the town at VGA in vfc mode, for the imbalance-against-nodes plot. At fidelity at, so the ring's
# node-to-node traffic is charged its contention.
# Sized to run here in minutes: scene.scale 0.5 and the first 8 frames.
name: allocation
base: ../warpengine.yaml
set:
  scene.name: town
  scene.scale: 0.5
  sim.frames: 8
  sim.fidelity: at
  sim.detail: predicted
  sim.trace: false
axes:
  host.allocation: [static, greedy, quasi_static]
  nodes: [4, 9, 16, 24]
full:
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
