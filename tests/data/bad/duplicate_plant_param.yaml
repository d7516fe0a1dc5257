# expect: plant.params.m: duplicate key 'm'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
  params: {m: 1.0, m: 2.0}
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
