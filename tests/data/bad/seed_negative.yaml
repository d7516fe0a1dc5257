# expect: simulation.seed: expected >= 0, found -3
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
  seed: -3
