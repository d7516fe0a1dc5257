# expect: name: duplicate key 'name' (first written at line 2, column 1)
name: bad
name: worse
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
