# expect: plant.define.a: column 5 of the expression: unknown name 'b': 'b' is defined later
name: bad_equations
plant:
  type: equations
  states: [p, v]
  controls: [u]
  define:
    a: 2 * b
    b: p + v
  equations:
    p: a
    v: u
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation: {t_end: 1}
