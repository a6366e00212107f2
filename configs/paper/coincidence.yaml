# An ablation, not a table of the paper's: oc's coincident-tile arbitration tolerance
# (host.oc_coincidence, the relative depth within which a segment covered by a better-sampled one
# counts as the same surface; the paper gives none) against selected tiles, overlap and error, for
# the three scenes at VGA, so the report can say by measurement how much of oc's difference from the
# paper's efficiency table this one free parameter makes.
# Sized to run here in minutes: scene.scale 0.5, the first 8 frames.
name: coincidence
base: ../warpengine.yaml
set:
  host.mode: oc
  scene.scale: 0.5
  sim.frames: 8
  sim.fidelity: analytic
  sim.detail: counts
  sim.trace: false
axes:
  scene.name: [town, helicopter, room]
  host.oc_coincidence: [0.02, 0.05, 0.1, 0.2, 0.3]
full:                  # the paper's rate, the whole typ path
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
