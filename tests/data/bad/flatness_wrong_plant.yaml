# expect: the flatness reference needs plant.type quadcopter, found 'pendulum'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: flatness
  trajectory: {type: lemniscate}
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
