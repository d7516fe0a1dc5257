# expect: reference_directory.yaml:9:9: reference.file:
# expect: bad/tables: expected a regular file, found a directory
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: tables
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
