# expect: controller.nh: N x nh = 5000 x 1000 = 5e+06 RK4 steps per evaluation exceed the limit of 1e+06
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: constant
  state: 0
  control: 0
controller:
  type: nmpc
  method: direct_shooting
  N: 5000
  dt: 0.1
  nh: 1000
  Q: 1
  R: 0.1
simulation:
  t_end: 0.2
