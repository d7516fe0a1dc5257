# expect: tables/header_not_printable.csv:1: column 2: expected a name of printable ASCII characters
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: tables/header_not_printable.csv
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
