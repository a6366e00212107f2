# Section 3.3's second load-balance table: the town at XVGA on 16 and 30 nodes and at HDTV on 16 and
# 32 nodes, vfc and oc, static allocation.
# Sized to run here in minutes: scene.scale 0.25 and the first 4 frames. Full size (`full`): whole
# paths, reference images at the output's sampling rate (scene.scale 1.7778 at XVGA, 2.7778 at HDTV).
name: loadbalance_hires
base: ../warpengine.yaml
set:
  scene.name: town
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  host.mode: [vfc, oc]
zip:
  - output.resolution: [XVGA, XVGA, HDTV, HDTV]
    nodes: [16, 30, 16, 32]
    scene.scale: [0.25, 0.25, 0.25, 0.25]
full:
  scene.scale: [1.7778, 1.7778, 2.7778, 2.7778]
  sim.frames: 0
run_args: [--no-truth]
