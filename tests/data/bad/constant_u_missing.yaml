# expect: controller.u: required key is missing
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
simulation:
  t_end: 1.0
