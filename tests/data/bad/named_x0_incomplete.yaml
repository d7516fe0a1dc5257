# expect: named_x0_incomplete.yaml:5:7: plant.x0: missing state 'omega': this key has no default, so a map names every state (theta, omega)
name: bad
plant:
  type: pendulum
  x0: {theta: 1.0}
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
