# The simulator's own dial (speed against accuracy, chart 1): every sim.fidelity (analytic, lt, at)
# at every sim.detail (predicted, counts, image) on the three scenes, VGA, 4 nodes. The report
# divides each point's wall time by its frames and compares its frame times with at + image's.
# No truth: judging a frame overlaps the next frame's planning, which at the image detail renders it,
# so it could not be timed apart. Run with -j 1 for clean wall times. Sized to run here in minutes:
# scene.scale 0.5, 4 frames.
name: fidelity
base: ../warpengine.yaml
set:
  scene.scale: 0.5
  sim.frames: 4
  sim.trace: false
axes:
  scene.name: [town, helicopter, room]
  sim.fidelity: [analytic, lt, at]
  sim.detail: [predicted, counts, image]
full:                  # the paper's scenes at full size; 8 frames, the first one start-up
  scene.scale: 1
  sim.frames: 8
run_args: [--no-truth]
