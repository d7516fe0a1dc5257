# expect: tables/unnamed_column.csv:1: column 3 has no name
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: tables/unnamed_column.csv
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
