# expect: plant.x0[0]: expected a finite number, found '.inf'
name: bad
plant:
  type: pendulum
  x0: [.inf, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
