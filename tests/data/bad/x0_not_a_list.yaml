# expect: plant.x0: expected a list of numbers or 'reference', found a map
name: bad
plant:
  type: pendulum
  x0: {a: 1}
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
