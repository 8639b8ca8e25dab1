# Small jobs for the Slurm tests (tests/slurm/slurm.sh): the demo sphere to
# coverage 0.3, two division lengths times two seeds, frequent checkpoints.
sweep: slurmtest
scene: ../../jobs/scenes/demo.yaml
checkpoint: {every_steps: 10000, every_seconds: 30}
slurm: {time: "10:00", max_running: 4, signal_seconds: 30}
set:
  stop.coverage: 0.3
axes:
  effects.division.length: [4 um, 6 um]
  seed: {from: 1, to: 2}
