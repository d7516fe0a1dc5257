# expect: tables/nul_byte.csv:3: a NUL byte in the table
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: tables/nul_byte.csv
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
