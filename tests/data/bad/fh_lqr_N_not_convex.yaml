# expect: controller.N: expected [Q N; N' R] positive semidefinite (a convex cost)
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: 0, control: 0}
simulation: {t_end: 1}
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  N: [[2], [0]]
