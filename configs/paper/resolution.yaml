# Section 3.1's resolution table: the overlap factor's invariance with output resolution (town,
# VGA 720x486, XVGA 1280x1024, HDTV 2000x1000), each mode. The reference images follow the output's
# sampling rate (scene.scale is relative to it), so tiles a pixel should stay about constant.
# Sized to run here in minutes: scene.scale 0.25 and the first 4 frames (the paper: scale 1, a
# shorter path than the efficiency table's).
name: resolution
base: ../warpengine.yaml
set:
  scene.name: town
  scene.scale: 0.25
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  output.resolution: [VGA, XVGA, HDTV]
  host.mode: [vfc, vfcts, oc]
run_args: [--no-truth]
