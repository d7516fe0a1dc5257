# expect: 12:8: plant.equations.v: column 1 of the expression: unknown name 'dmap' (did you mean 'damp'?)
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  params: {mu: 1.5}
  define:
    damp: mu*(1 - p^2)
  equations:
    p: v
    v: dmap*v - p + u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
