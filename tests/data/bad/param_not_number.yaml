# expect: plant.params.m: expected a number, found 'heavy'
name: bad
plant:
  type: pendulum
  params: {m: heavy}
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
