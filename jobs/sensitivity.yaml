# What the free parameters do (the reproduction, docs/reproduction.md): the paper's
# sphere (l_d = 6 um, to coverage 1.3) with the noise amplitude eta0, which
# the paper does not give, at 100, 1000 (colony's default) and 3000 pN, and
# with the contact stiffness Y at a quarter of the paper's, 6 seeds each.
# Not a fit: it shows how far rho_dot/rho and the order profile move with
# them, next to the gap between our rho_dot/rho and the paper's. (Not 0 pN:
# without noise a run rebuilds its neighbour list ~145x as often and is ~5x
# slower, which we have not explained yet; see docs/reproduction.md.)
sweep: sensitivity
scene: scenes/sphere.yaml
checkpoint: {every_seconds: 60}
set:
  output.frame_every: 4 h
  analysis: {coverages: [0.2, 0.4, 0.6, 0.8, 1.0]}
cases:
  - axes: {effects.noise.amplitude: [100 pN, 1000 pN, 3000 pN], seed: {from: 1, to: 6}}
  - set: {effects.contact.stiffness: 1 MPa}
    axes: {seed: {from: 1, to: 6}}
