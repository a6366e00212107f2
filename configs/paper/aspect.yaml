# An ablation behind section 3.1's resolution table: tiles a pixel against the image's aspect. The
# paper's three resolutions differ in aspect (VGA 720x486 is 1.48:1, XVGA 1.25:1, HDTV 2:1) under one
# horizontal field of view, so each sees a different band of the scene above and below the horizon.
# Here XVGA's and HDTV's widths also run at VGA's aspect (1280x864, 2000x1350), the reference
# images at the same rate: if tiles a pixel holds across widths at one aspect, the table's spread
# is the aspect's. Sized to run here in seconds: a quarter of the rate and the first 4 frames.
name: aspect
base: ../warpengine.yaml
set:
  scene.name: town
  host.mode: vfc
  sim.frames: 4
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
zip:
  - output.resolution: [VGA, XVGA, HDTV, 1280x864, 2000x1350]
    scene.scale: [0.25, 0.4444, 0.6944, 0.4444, 0.6944]
full:                  # the full rate, the whole typ path (as the resolution table)
  scene.scale: [1, 1.7778, 2.7778, 1.7778, 2.7778]
  sim.frames: 0
run_args: [--no-truth]
