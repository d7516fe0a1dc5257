# expect: simulation.rtol: expected a number > 0, found -1e-06
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
  rtol: -1e-6
