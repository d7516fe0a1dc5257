# The pendulum of scenarios/pendulum_nmpc_dt.yaml with its right-hand side
# written as equations (plant.type equations) instead of the built-in
# plant; a test runs both and finds the same closed loop to 1e-9.
name: equations_pendulum
plant:
  type: equations
  states: [theta, omega]
  controls: [tau]
  params: {m: 1.0, g: 9.81, L: 1.0, b: 0.0}
  define:
    mL2: m * L * L
  equations:
    theta: omega
    omega: -(g / L) * sin(theta) - (b / mL2) * omega + tau / mL2
  units: {theta: rad, omega: rad/s, tau: N m}
  x0: [1.0, 0.0]
reference:
  type: constant
  state: 0
  control: 0
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  nh: 2
  Q: 1
  QN: 1
  R: 0.1
  x_lower: [-1.5707963267948966, -5]
  x_upper: [1.5707963267948966, 5]
  u_lower: -10
  u_upper: 10
simulation:
  t_end: 0.2
