# expect: duplicate_key.yaml:9:3: simulation.t_end: duplicate key 't_end' (first written at line 8, column 3)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
  t_end: 2.0
