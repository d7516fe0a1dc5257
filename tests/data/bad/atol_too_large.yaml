# expect: simulation.atol: expected a tolerance in [1e-14, 1), found 5
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
  atol: 5
