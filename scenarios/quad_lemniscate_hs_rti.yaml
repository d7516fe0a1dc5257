# quad_lemniscate_hs with real-time iterations: one QP per sample,
# linearised at the shifted previous plan before the state is read
# (preparation), then solved once the state is known (feedback). solves.csv
# records both phases' times (prepare_wall_s, feedback_wall_s).
name: quad_lemniscate_hs_rti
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
  solver: sqp
  sqp:
    hessian: gauss_newton
    rti: true
simulation:
  t_end: 2.5
