# expect: controller.rtol: expected a tolerance in [1e-14, 1), found 1
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: constant
  state: 0
  control: 0
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  rtol: 1
simulation:
  t_end: 1.0
