# expect: output.dt: expected >= 0, found -0.1
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
output: {dt: -0.1}
