# expect: simulation.t_end: expected t_end > t0
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
