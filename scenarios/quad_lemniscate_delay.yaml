# One sample of computation delay on the quadcopter lemniscate
# (quad_lemniscate_hs) whose controller believes the mass 10 % high (2.2 kg
# against the plant's 2 kg). The control computed from the measurement at
# t_k is applied at t_k+1, the NMPC started from the state its model predicts
# for t_k+1 with the control applied meanwhile. That prediction is exact when
# the model is (the delayed loop then matches the ideal one to the RK4
# error); here the model is wrong, so the delay costs tracking accuracy. Run
# with --set controller.delay=0 for the undelayed loop with the same model.
name: quad_lemniscate_delay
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
  delay: 1
  model:
    params: {m: 2.2}
simulation:
  t_end: 2.5
