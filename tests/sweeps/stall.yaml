# A job that makes no progress towards its stop (tests/scenes/stall/outlets.yaml):
# failed by the no-progress guard, with a checkpoint of where it stood.
sweep: stall
scene: ../scenes/stall/outlets.yaml
checkpoint: {every_steps: 1000000, every_seconds: 600}
set: {seed: 1}
