# The quadcopter lemniscate (quad_lemniscate_hs) measuring only its position
# and yaw, through noise (1 cm, 0.01 rad), every sample: an extended Kalman
# filter estimates the attitude and the velocities from them (the controller's
# model, its exact Jacobian over the sample), and the NMPC tracks the estimate.
name: quad_lemniscate_ekf
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: lemniscate, tfac: 1.2}
controller:
  type: nmpc
  method: hermite_simpson
  N: 10
  dt: 0.1
  Q: 1
  QN: 3
  R: 0.01
  u_lower: 0
  u_upper: 20
  warm_start: shift
measurement:
  states: [x, y, z, psi]
  noise_std: [0.01, 0.01, 0.01, 0.01]
estimator:
  type: ekf
  # model error per sample: positions, angles, velocities, angular rates
  process_std: [0.001, 0.001, 0.001, 0.01, 0.01, 0.01, 0.02, 0.02, 0.02, 0.1, 0.1, 0.1]
  P0_std: 0.01
simulation:
  t_end: 2.5
  seed: 1
