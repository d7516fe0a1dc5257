# expect: controller.Q: expected a diagonal of 2 numbers, found 3
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  Q: [1, 1, 1]
  R: 1
simulation:
  t_end: 1.0
