# expect: output.dt: 1e+07 output rows
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 10
output:
  dt: 1.0e-6
