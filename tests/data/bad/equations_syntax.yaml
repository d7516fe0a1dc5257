# expect: 9:8: plant.equations.v: column 11 of the expression: expected ')' to close the '(' at column 1, found the end of the expression
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v
    v: (p + u * v
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
