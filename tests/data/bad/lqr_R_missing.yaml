# expect: controller.R: required key is missing
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  Q: 1
simulation:
  t_end: 1.0
