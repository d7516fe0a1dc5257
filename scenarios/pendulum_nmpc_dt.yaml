# The reference's NMPC test (spec 7.1): pendulum from [1, 0] to rest,
# direct_transcription, N = 5, dt = 0.1, Q = QN = I, R = 0.1, |u| <= 10, 0.2 s.
name: pendulum_nmpc_dt
plant:
  type: pendulum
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
