# One sample of computation delay on the pendulum held upright (theta = pi):
# NMPC with direct_transcription, dt = 0.1, from 0.4 rad off. The control
# computed from the measurement at t_k is applied at t_k+1, the prediction
# started from the state the model predicts for t_k+1. Run with
# --set controller.delay=0 for the ideal loop.
name: pendulum_delay
plant:
  type: pendulum
  x0: [2.7415926535897931, 0.0]
reference:
  type: constant
  state: [3.1415926535897931, 0.0]
  control: 0
controller:
  type: nmpc
  method: direct_transcription
  N: 10
  dt: 0.1
  nh: 2
  Q: [10, 1]
  R: 0.1
  u_lower: -10
  u_upper: 10
  delay: 1
simulation:
  t_end: 4.0
