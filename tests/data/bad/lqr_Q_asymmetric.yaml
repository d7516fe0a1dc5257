# expect: controller.Q: expected a symmetric matrix
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  Q: [[1, 2], [0, 1]]
  R: 1
simulation:
  t_end: 1.0
