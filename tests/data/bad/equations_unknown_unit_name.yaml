# expect: plant.units.w: 'w' is neither a state nor a control
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations:
    p: v
    v: u
  units: {p: m, w: m/s}
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
