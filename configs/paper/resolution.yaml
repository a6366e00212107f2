# Section 3.1's resolution table: the overlap factor's invariance with output resolution (town,
# VGA 720x486, XVGA 1280x1024, HDTV 2000x1000), each mode. As in the paper the reference images
# follow the output's sampling rate: scene.scale is relative to VGA's (1: 1K x 1K cube faces), so it
# moves with the output's width (x 1280/720 for XVGA, x 2000/720 for HDTV), and tiles a pixel should
# stay about constant. Sized to run here in minutes: a quarter of that rate (0.25 at VGA) and the
# first 4 frames (the paper: the full rate, a shorter path than the efficiency table's).
name: resolution
base: ../warpengine.yaml
set:
  scene.name: town
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
zip:
  - {output.resolution: [VGA, XVGA, HDTV], scene.scale: [0.25, 0.4444, 0.6944]}
axes:
  host.mode: [vfc, vfcts, oc]
full:                  # the full rate, the whole typ path
  scene.scale: [1, 1.7778, 2.7778]
  sim.frames: 0
run_args: [--no-truth]
