# expect: reference_dev_zero.yaml:8:9: reference.file: /dev/zero: expected a regular file, found a character device
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: /dev/zero
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
