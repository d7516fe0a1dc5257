# expect: (did you mean 'discrete'?)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  mode: discrit
  Q: 1
  R: 1
simulation:
  t_end: 1.0
