# Quadcopter NMPC along the lemniscate (notebook 03): direct_shooting,
# N = 10, dt = 0.1, Q = I, QN = 3I, R = 0.01I, 0 <= u <= 20, 2.5 s.
name: quad_lemniscate_ds
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: lemniscate, tfac: 1.2}
controller:
  type: nmpc
  method: direct_shooting
  N: 10
  dt: 0.1
  nh: 2
  Q: 1
  QN: 3
  R: 0.01
  u_lower: 0
  u_upper: 20
  warm_start: shift
  threads: 2     # the intervals' derivatives on both cores; results identical to threads: 1
simulation:
  t_end: 2.5
