# expect: simulation.t_end: 1e+07 output rows exceed the limit of 1e+06 (t_end - t0 = 100000 s every 0.01 s)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 100000
