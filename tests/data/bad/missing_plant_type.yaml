# expect: plant.type: required key is missing
name: bad
plant:
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
