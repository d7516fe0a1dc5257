# expect: overlong_utf8.yaml:2:17: (text): invalid UTF-8 (byte 0xc0): expected UTF-8 text
description: "a À¯ b"
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
