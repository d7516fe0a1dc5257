# expect: invalid_utf8.yaml:2:9: (text): invalid UTF-8 (byte 0xff)
name: baÿd
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
