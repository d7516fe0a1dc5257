# expect: plant.x0[1]: expected a number, found 'zero'
name: bad
plant:
  type: pendulum
  x0: [1.0, zero]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
