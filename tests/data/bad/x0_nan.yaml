# expect: plant.x0[1]: expected a finite number, found '.nan'
name: bad
plant:
  type: pendulum
  x0: [1.0, .nan]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
