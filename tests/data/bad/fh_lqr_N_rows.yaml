# expect: controller.N: expected 2 rows (one per state), found 1
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: 0, control: 0}
simulation: {t_end: 1}
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  N: [[0.1]]
