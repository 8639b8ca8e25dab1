# One longer job for the Slurm interruption tests (tests/slurm/slurm.sh):
# the demo sphere to coverage 0.5 with a checkpoint every 20,000 steps.
sweep: slurmlong
scene: ../../jobs/scenes/demo.yaml
checkpoint: {every_steps: 20000, every_seconds: 30}
set:
  stop.coverage: 0.5
