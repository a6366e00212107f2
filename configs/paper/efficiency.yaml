# Section 3.1's efficiency table: selected tiles, overlap factor and error for the three scenes and
# the three host tile-selection modes, at VGA with 128x128 regions and 4 nodes.
# Sized to run here in minutes: reference images at half the output's sampling rate (scene.scale
# 0.5; the paper samples at the output's rate, scale 1) and the first 8 frames of each typ path
# (the paper: whole paths). The engine's timing does not change these figures, so the fastest
# fidelity (analytic) is used; counts detail measures the error by warping every tile.
name: efficiency
base: ../warpengine.yaml
set:
  scene.scale: 0.5
  sim.frames: 8
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  scene.name: [town, helicopter, room]
  host.mode: [vfc, vfcts, oc]
full:                  # the paper's size: scripts/sweep --full, scripts/paper
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
