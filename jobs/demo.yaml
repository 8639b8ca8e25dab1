# The demo sweep: two division lengths times three seeds on a small sphere
# (jobs/scenes/demo.yaml, radius 9 um, grown to coverage 1.0). Finishes in
# well under two minutes on two cores: tools/demo submits, runs and
# aggregates it.
sweep: demo
scene: scenes/demo.yaml
checkpoint: {every_steps: 50000, every_seconds: 30}
axes:
  effects.division.length: [4 um, 6 um]
  seed: {from: 1, to: 3}
