# Appendix 2: communication a frame on the town for VGA, XVGA and HDTV along typ and along rot
# (90 degrees a second), vfc and oc, 4 nodes, static allocation.
# Sized to run here in minutes: scene.scale 0.25 and the first 30 frames (the paper: scale 1, whole
# paths; rot turns a full circle in 4 s).
name: appendix2
base: ../warpengine.yaml
set:
  scene.name: town
  scene.scale: 0.25
  sim.frames: 30
  sim.fidelity: analytic
  sim.detail: predicted
  sim.trace: false
axes:
  output.resolution: [VGA, XVGA, HDTV]
  scene.path: [typ, rot]
  host.mode: [vfc, oc]
run_args: [--no-truth]
