# expect: controller.u: expected a scalar or 1 numbers (one per control), found 2
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0, 1.0]
simulation:
  t_end: 1.0
