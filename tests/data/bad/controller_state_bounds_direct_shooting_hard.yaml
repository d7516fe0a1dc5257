# expect: controller.x_lower: direct_shooting has no state variables, so no state bounds
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: nmpc
  method: direct_shooting
  N: 5
  Q: 1
  R: 0.1
  x_lower: [-1, -5]
simulation:
  t_end: 0.2
