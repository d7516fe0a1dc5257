# expect: controller.N: unknown key 'N'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
  N: 10
simulation:
  t_end: 1.0
