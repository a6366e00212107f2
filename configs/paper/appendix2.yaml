# Appendix 2: communication a frame on the town for VGA, XVGA and HDTV along typ and along rot
# (90 degrees a second), vfc and oc, 4 nodes, static allocation.
# Sized to run here in minutes: scene.scale 0.25 and the first 30 frames. Full size (`full`): whole
# paths (rot turns a full circle in 4 s) and, as in resolution.yaml, reference images that follow
# the output's sampling rate (scene.scale 1 at VGA: 1K x 1K cube faces, 2.7778 at HDTV).
name: appendix2
base: ../warpengine.yaml
set:
  scene.name: town
  sim.frames: 30
  sim.fidelity: analytic
  sim.detail: predicted
  sim.trace: false
zip:
  - {output.resolution: [VGA, XVGA, HDTV], scene.scale: [0.25, 0.25, 0.25]}
axes:
  scene.path: [typ, rot]
  host.mode: [vfc, oc]
full:
  scene.scale: [1, 1.7778, 2.7778]
  sim.frames: 0
run_args: [--no-truth]
