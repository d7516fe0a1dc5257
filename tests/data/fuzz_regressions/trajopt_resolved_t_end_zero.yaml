# The acrobot notebook's swing-up: Hermite-Simpson trajectory optimisation
# from hanging down to upright in 4 s (N = 21, |tau| <= 8), then replays of
# the plan open loop and under a finite-horizon LQR to t = 6 s.
name: acrobot_swingup
plant:
  type: acrobot
  params: {m1: 1.0, m2: 1.0, l1: 1.0, lc1: 0.5, lc2: 1.0, I1: 0.333, I2: 1.33, g: 9.81}
  x0: [0.0, 0.0, 0.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 21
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
    R: 1
    nominal_interpolation: cubic
output:
  dt: 0.01
