# 32 axes at the top and 32 in a case, with a precision target: its seed axis is the 65th
sweep: axes65
scene:
  surface: {kind: sphere, radius: 9 um}
  effects: {growth: {}, division: {length: 3 um}, contact: {}}
  initial: {kind: single}
  stop: {coverage: 0.5}
  analysis: {coverages: [0.5], slices: 6, observables: [order]}
precision: {observable: S, frame: {coverage: 0.5}, standard_error: 0.05, seeds: {pilot: 2, max: 3}}
axes: {cells.diameter: [1 um], cells.drag: [200 Pa*h], effects.growth.rate: [3 um/h], effects.growth.spread: [0.5], effects.division.length: [3 um], effects.contact.stiffness: [4 MPa], integrator.dt: [0.1 s], neighbours.skin: [0.5 um], output.frame_every: [1 h], output.series_every: [0.01 h], analysis.slices: [6], analysis.bin_width: [2 um], analysis.velocity_window: [0.05 h], analysis.bulk_min_coverage: [0.6], guards.stability: [2], guards.max_overlap: [0 um], name: [n], initial.kind: [single], initial.length: [2 um], initial.angle: [0 deg], stop.coverage: [0.5], surface.radius: [9 um], surface.kind: [sphere], integrator.method: [euler], output.stress: [false], output.analysis_frames: [false], effects.division.tilt: [0 deg], guards.no_progress: [10], integrator.safety: [0.5], integrator.tolerance: [0.1 um], integrator.dt_min: [0.001 s], integrator.dt_max: [60 s]}
cases:
  - axes: {cells.diameter: [1 um], cells.drag: [200 Pa*h], effects.growth.rate: [3 um/h], effects.growth.spread: [0.5], effects.division.length: [3 um], effects.contact.stiffness: [4 MPa], integrator.dt: [0.1 s], neighbours.skin: [0.5 um], output.frame_every: [1 h], output.series_every: [0.01 h], analysis.slices: [6], analysis.bin_width: [2 um], analysis.velocity_window: [0.05 h], analysis.bulk_min_coverage: [0.6], guards.stability: [2], guards.max_overlap: [0 um], name: [n], initial.kind: [single], initial.length: [2 um], initial.angle: [0 deg], stop.coverage: [0.5], surface.radius: [9 um], surface.kind: [sphere], integrator.method: [euler], output.stress: [false], output.analysis_frames: [false], effects.division.tilt: [0 deg], guards.no_progress: [10], integrator.safety: [0.5], integrator.tolerance: [0.1 um], integrator.dt_min: [0.001 s], integrator.dt_max: [60 s]}
