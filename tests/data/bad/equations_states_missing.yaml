# expect: plant.states: required key is missing
name: bad_equations
plant:
  type: equations
  controls: [u]
  equations:
    p: v
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
