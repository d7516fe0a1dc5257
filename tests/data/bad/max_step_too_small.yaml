# expect: simulation.max_step: at least 1e+09 integrator steps
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
  max_step: 1.0e-9
