# expect: controller.dt: 1e+07 controller samples
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  mode: discrete
  dt: 1.0e-6
  Q: 1
  R: 1
simulation:
  t_end: 10
