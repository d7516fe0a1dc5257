# expect: plant.equations.v: state 'v' has no equation
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
