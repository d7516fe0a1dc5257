# expect: name: expected printable text, found the control character \x00 at character 2
name: "a\0b"
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
