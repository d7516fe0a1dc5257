# expect: (text): invalid UTF-8 (byte 0xed)
name: "í €"
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
