# expect: 7:14: plant.equations: expected a map of name: expression, found a list of 2 items
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations: [v, u]
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
