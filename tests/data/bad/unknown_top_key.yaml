# expect: unknown key 'outptu' (did you mean 'output'?)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
outptu: {dt: 0.1}
