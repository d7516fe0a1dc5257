# expect: plant.params.mass: unknown parameter 'mass' for plant 'pendulum'
name: bad
plant:
  type: pendulum
  params: {mass: 2.0}
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
