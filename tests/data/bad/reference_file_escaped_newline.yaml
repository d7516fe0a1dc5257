# expect: reference.file: expected printable text, found the control character \x0a
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: table
  file: "ref\n.csv"
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
