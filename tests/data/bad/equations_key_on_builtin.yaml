# expect: plant.equations: unknown key
name: bad_equations
plant:
  type: pendulum
  equations: {theta: omega}
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
