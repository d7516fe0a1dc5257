# expect: plant.equations.p: column
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v + (p > 0)
    v: u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
