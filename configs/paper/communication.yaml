# Communication along the path, frame by frame, for the report's plot: the town at VGA on 4 nodes,
# vfc, along typ (a drive that crosses into the next cell near frame 114, 3.8 s in: 4 of the 8
# panoramas change) and rot (90 degrees a second, 120 frames a full turn).
# Sized to run here in minutes: scene.scale 0.25 and the first 150 frames, predicted detail.
name: communication
base: ../warpengine.yaml
set:
  scene.name: town
  scene.scale: 0.25
  sim.frames: 150
  sim.fidelity: analytic
  sim.detail: predicted
  sim.trace: false
axes:
  scene.path: [typ, rot]
  host.mode: [vfc, oc]          # oc for the cell transition's cost in oc
full:
  scene.scale: 1
  sim.frames: 0
run_args: [--no-truth]
