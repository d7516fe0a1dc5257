# expect: x0: reference needs a reference with a state part
name: bad
plant:
  type: pendulum
  x0: reference
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
