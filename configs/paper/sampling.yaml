# An ablation, not a table of the paper's: the reference images' sampling rate (scene.scale) against
# selected tiles, overlap factor and error, for the three scenes in vfc and oc mode at VGA, so the
# report can say by measurement how much of a difference from the paper's efficiency table comes from
# a sampling rate other than the paper's (scale 1: the output's rate).
# Sized to run here in minutes: scene.scale 0.25 and 0.5, the first 8 frames.
name: sampling
base: ../warpengine.yaml
set:
  sim.frames: 8
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  scene.name: [town, helicopter, room]
  host.mode: [vfc, oc]
  scene.scale: [0.25, 0.5]
full:                  # the whole typ path at a quarter, half, three quarters and the full rate
  scene.scale: [0.25, 0.5, 0.75, 1]
  sim.frames: 0
run_args: [--no-truth]
