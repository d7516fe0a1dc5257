# expect: controller.R: expected a symmetric positive definite matrix
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  Q: 1
  R: 0
simulation:
  t_end: 1.0
