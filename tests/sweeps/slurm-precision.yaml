# A precision sweep for the Slurm tests (tests/slurm/slurm.sh): two groups of
# a small fast sphere, a pilot of 3 seeds each, at most 6; the target is out
# of reach, so each group takes 6 and a second array runs the last 3.
sweep: slurmprec
scene: ../../jobs/scenes/demo.yaml
slurm: {time: "10:00", max_running: 4, signal_seconds: 30}
set:
  stop.coverage: 0.5
  effects.division.length: 3 um
  surface.radius: 5 um
  integrator.dt: 0.1 s
  analysis: {coverages: [0.25, 0.5], slices: 6, observables: [order, density]}
axes:
  effects.growth.spread: [0.3, 0.5]
precision:
  observable: S
  frame: {coverage: 0.5}
  slices: upper-half
  standard_error: 0.02
  seeds: {pilot: 3, max: 6}
