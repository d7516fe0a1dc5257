# expect: plant.equations.q: 'q' is not a state
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v
    v: u
    q: p
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
