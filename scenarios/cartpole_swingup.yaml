# Cart-pole swing-up, the plant written as equations: a cart of mass M on a
# rail, pushed by a horizontal force F, carries a pole (a point mass m at
# distance l from the pivot, frictionless). theta = 0 hangs down, theta = pi
# is upright. Hermite-Simpson trajectory optimisation from rest hanging down
# to rest upright in 2.5 s, with the cart kept within |x| <= 1 m of the rail's
# centre and |F| <= 12 N (the plan rides the force bound on its first swings
# and reaches x = 0.94 m); then the plan replayed open loop (it falls off the
# unstable upright) and under the stabilizing finite-horizon LQR, clipped to
# the same force bound, to 4 s. Vectors by state and control name.
name: cartpole_swingup
plant:
  type: equations
  states: [x, theta, dx, dtheta]
  controls: [F]
  params: {M: 1.0, m: 0.3, l: 0.5, g: 9.81}   # kg, kg, m, m/s^2
  define:
    s: sin(theta)
    c: cos(theta)
    den: M + m*s^2
  equations:
    x: dx
    theta: dtheta
    dx: (F + m*s*(l*dtheta^2 + g*c)) / den
    dtheta: (-F*c - m*l*dtheta^2*c*s - (M + m)*g*s) / (l*den)
  units: {x: m, theta: rad, dx: m/s, dtheta: rad/s, F: N}
  x0: {x: 0, theta: 0, dx: 0, dtheta: 0}
trajopt:
  method: hermite_simpson
  N: 50
  tf: 2.5
  Q: 0
  QN: 0
  R: 0.01
  x_lower: {x: -1.0}
  x_upper: {x: 1.0}
  u_lower: {F: -12}
  u_upper: {F: 12}
  x_goal: {theta: 3.141592653589793}
  terminal_state_constraint: true
  terminal_control_constraint: true
  state_guess: {type: line}
replay:
  t_end: 4.0
  lqr:
    Q: {x: 10, theta: 50, dx: 1, dtheta: 1}
    R: 0.01
output:
  dt: 0.01
