# The simulator's own dial (speed against accuracy, chart 1): every sim.fidelity (analytic, lt, at)
# at every sim.detail (predicted, counts, image) on the three scenes, VGA, 4 nodes. The report
# divides each point's wall time by its frames and compares its frame times with at + image's; the
# image detail's frames are judged against the ray-cast truth (PSNR), whose time the manifest keeps
# apart from the frames'. Run with -j 1 for clean wall times. Sized to run here in minutes:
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
