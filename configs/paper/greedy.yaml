# Section 3.3's greedy allocation (the hottest region to the least busy node, every frame) on the
# town at HDTV in oc mode (and vfc), 16 and 32 nodes, against static interleaving: time imbalance, sustained
# fps and the node-to-node storm (the paper: at most 26,594 tiles a frame). At fidelity at, so that
# the ring's contention shows in the frame time.
# Sized to run here in minutes: scene.scale 0.25 and the first 4 frames.
name: greedy
base: ../warpengine.yaml
set:
  scene.name: town
  output.resolution: HDTV
  scene.scale: 0.25
  sim.frames: 4
  sim.fidelity: at
  sim.detail: counts
  sim.trace: false
axes:
  host.mode: [oc, vfc]              # the paper's is oc; vfc beside it
  nodes: [16, 32]
  host.allocation: [greedy, static]
# Full size (`full`): HDTV's reference images (2.8K cube faces, scene.scale 2.7778) and the paper's
# case alone (oc), over the first 120 frames (4 s, to just past the cell transition at frame 114): a
# frame costs 2.3 s here at 32 nodes, so the whole path (478 frames) would take 18 minutes a point.
full:
  scene.scale: 2.7778
  sim.frames: 120
  host.mode: [oc]
run_args: [--no-truth]
