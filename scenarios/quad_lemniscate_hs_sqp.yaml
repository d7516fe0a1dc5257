# quad_lemniscate_hs solved by SQP on the stagewise interior-point QP
# (solvers/sqp_solver.h, solvers/collocation_sqp.h: the implicit
# Hermite-Simpson defects solved for x_{k+1}, the state augmented with the
# knot's control for the linear hold) instead of Ipopt: the same NLP, the
# same optimum (tests/unit/test_sqp_solver.cc checks the applied controls
# against Ipopt's).
name: quad_lemniscate_hs_sqp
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
    hessian: gauss_newton   # the tracking cost is least squares
    tol: 1.0e-8             # NLP KKT residual, absolute
simulation:
  t_end: 2.5
