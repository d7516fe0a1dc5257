# expect: plant.define.a: the define 'a' shadows a define of that name
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  define:
    a: p
    a: v
  equations:
    p: a
    v: u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
