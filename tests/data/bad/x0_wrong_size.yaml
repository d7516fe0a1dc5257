# expect: plant.x0: expected 2 numbers (one per state of pendulum), found 3
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0, 3.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
