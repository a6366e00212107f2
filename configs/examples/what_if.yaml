# A first what-if: how do 4 and 8 nodes fare on a 1 Gb/s and an 8 Gb/s ring? The town along typ,
# its reference images at a quarter of the paper's sampling rate and its first 8 frames, so the
# 4 points take about a minute. Copy it, change the axes (any config key: `warpengine-sim config
# list`), and run it with scripts/sweep.
name: what_if
base: ../warpengine.yaml
set:
  scene.scale: 0.25
  sim.frames: 8
  sim.trace: false
axes:
  nodes: [4, 8]
  ring.bandwidth: [1 Gb/s, 8 Gb/s]
run_args: [--no-truth]
