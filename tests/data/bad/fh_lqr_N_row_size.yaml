# expect: controller.N[1]: expected 1 numbers (one per control), found 2
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: 0, control: 0}
simulation: {t_end: 1}
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  N: [[0.1], [0.1, 0.2]]
