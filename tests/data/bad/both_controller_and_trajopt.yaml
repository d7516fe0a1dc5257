# expect: either a controller (run) or a trajopt section, not both
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
trajopt: {tf: 1.0, Q: 1, R: 1}
