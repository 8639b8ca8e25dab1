# A small precision sweep (docs/sweeps.md): two spreads of the growth rate on
# a small sphere, each asking for S at coverage 0.5 to a standard error of
# 0.08 in every upper slice, from a pilot of 4 seeds, at most 12. Seconds to run.
sweep: demo-precision
scene: scenes/demo.yaml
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
  standard_error: 0.08
  seeds: {pilot: 4, max: 12}
