# expect: tables/duplicate_column.csv:1: column 'theta' appears twice (columns 2 and 3)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: tables/duplicate_column.csv
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
