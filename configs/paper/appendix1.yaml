# Appendix 1: host-to-engine and node-to-node tiles a frame (mean and max) along typ, for the three
# scenes, vfc and oc, at VGA on 4 nodes with static interleaved allocation and drop-unused tile
# caches (the paper's assumptions). Predicted detail: the tiles moved do not depend on n.
# Sized to run here in minutes: scene.scale 0.5 and the first 30 frames (one second) of each path.
name: appendix1
base: ../warpengine.yaml
set:
  scene.path: typ
  scene.scale: 0.5
  sim.frames: 30
  sim.fidelity: analytic
  sim.detail: predicted
  sim.trace: false
axes:
  scene.name: [town, helicopter, room]
  host.mode: [vfc, oc]
full:
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
