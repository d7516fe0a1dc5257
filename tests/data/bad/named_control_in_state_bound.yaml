# expect: controller.x_lower.u: 'u' is a control, not a state: this key takes one value per state (p, v)
name: bad
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations: {p: v, v: u}
  x0: [0, 0]
reference: {type: constant, state: 0, control: 0}
controller:
  type: nmpc
  method: hermite_simpson
  Q: 1
  R: 0.1
  x_lower: {u: -1}
simulation:
  t_end: 0.2
