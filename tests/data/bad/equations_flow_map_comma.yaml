# expect: plant.equations.u): expected an expression, found nothing (null) (inside {...} a comma ends the entry
name: flow
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations: {p: v, v: min(p, u)}
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
