# expect: controller.dt: expected a number > 0, found 0
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  mode: discrete
  dt: 0
  Q: 1
  R: 1
simulation:
  t_end: 1.0
