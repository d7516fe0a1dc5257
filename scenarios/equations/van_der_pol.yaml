# The Van der Pol oscillator of issue 15, written as equations, brought from
# its limit cycle to rest by Hermite-Simpson NMPC with |u| <= 2.
name: equations_van_der_pol
plant:
  type: equations
  states: [p, v]
  controls: [u]
  params: {mu: 1.5}        # --set plant.params.mu=2
  define:
    damp: mu*(1 - p^2)
  equations:
    p: v
    v: damp*v - p + u
  x0: [1.0, 0.0]
reference:
  type: constant
  state: 0
  control: 0
controller:
  type: nmpc
  method: hermite_simpson
  N: 20
  dt: 0.1
  Q: [10, 1]
  R: 0.1
  u_lower: -2
  u_upper: 2
simulation:
  t_end: 6.0
