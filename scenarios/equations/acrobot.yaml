# The swing-up of scenarios/acrobot_swingup.yaml (N = 41) with the acrobot written
# as equations (the manipulator equations M(q) qdd + h = B tau solved by
# Cramer's rule); a test finds the same plan and replays as the built-in plant.
name: equations_acrobot_swingup
plant:
  type: equations
  states: [q1, q2, dq1, dq2]
  controls: [tau]
  params: {m1: 1.0, m2: 1.0, l1: 1.0, lc1: 0.5, lc2: 1.0, I1: 0.333, I2: 1.33, g: 9.81}
  define:
    c2: cos(q2)
    s2: sin(q2)
    s1: sin(q1)
    s12: sin(q1 + q2)
    a: m2 * l1 * lc2
    m11: I1 + I2 + m2 * l1 * l1 + 2 * a * c2
    m12: I2 + a * c2
    m22: I2
    h1: -m1 * g * lc1 * s1 - m2 * g * (l1 * s1 + lc2 * s12) - (-2 * a * s2 * dq2 * dq1 - a * s2 * dq2 * dq2)
    h2: -m2 * g * lc2 * s12 + tau - a * s2 * dq1 * dq1
    det: m11 * m22 - m12 * m12
  equations:
    q1: dq1
    q2: dq2
    dq1: (m22 * h1 - m12 * h2) / det
    dq2: (-m12 * h1 + m11 * h2) / det
  units: {q1: rad, q2: rad, dq1: rad/s, dq2: rad/s, tau: N m}
  x0: [0.0, 0.0, 0.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 41
  tf: 4.0
  Q: 0
  QN: 0
  R: 10
  u_lower: -8
  u_upper: 8
  x_goal: [3.141592653589793, 0.0, 0.0, 0.0]
  u_goal: 0
  terminal_state_constraint: true
  terminal_control_constraint: true
  state_guess:
    type: waypoints
    times: [0.0, 0.2, 1.4, 2.0, 4.0]
    values:
      - [0.0, 0.0, 0.0, 0.0]
      - [0.35, -0.71, 2.63, -5.34]
      - [-1.19, 0.77, -6.87, 15.17]
      - [1.12, 2.48, 5.99, -3.22]
      - [3.141592653589793, 0.0, 0.0, 0.0]
  control_guess: {type: none}
replay:
  open_loop: true
  stabilized: true
  t_end: 6.0
  lqr:
    Q: [10, 10, 1, 1]
    Qf: [10, 10, 1, 1]
    R: 0.1
    nominal_interpolation: cubic
output:
  dt: 0.01
