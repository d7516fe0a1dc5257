# expect: plant.states[1]: a name cannot be 'sin': it is a function name
name: bad_equations
plant:
  type: equations
  states: [p, sin]
  controls: [u]
  equations:
    p: v
    sin: u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
