# expect: plant.equations.p: a second equation for state 'p'
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v
    v: u
    p: 2*v
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
