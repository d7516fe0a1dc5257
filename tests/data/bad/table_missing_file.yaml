# expect: cannot open file
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: does_not_exist.csv
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
