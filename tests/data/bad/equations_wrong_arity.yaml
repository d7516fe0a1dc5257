# expect: plant.equations.v: column 1 of the expression: 'atan2' takes 2 arguments
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v
    v: atan2(p) + u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
