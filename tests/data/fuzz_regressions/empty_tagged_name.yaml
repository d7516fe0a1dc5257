# expect: controllerdefinite matrix
name: !!str?bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  Q: 1
  R: 5
simulation:
  t_end: 1.0
