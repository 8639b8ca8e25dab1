# One short job with frequent checkpoints, for the resume tests.
sweep: resume
scene: ../../jobs/scenes/demo.yaml
checkpoint: {every_steps: 20000, every_seconds: 30}
axes:
  stop.coverage: [0.6]
