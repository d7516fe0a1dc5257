# expect: plant.x0: expected a list of numbers, a map {state: number} or 'reference', found '1.5'
name: bad
plant:
  type: pendulum
  x0: 1.5
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
