# The reference's finite-horizon LQR test (spec 7.2): nominal x0 = 0,
# u0 = u_eq over [0, 10], Qf = Q; a time-varying-gain regulator.
name: planar_quadrotor_lqr_finite_horizon
plant:
  type: planar_quadrotor
  x0: [1.5, 1.5, 0.7853981633974483, 0.5, 0.5, 0.5]
reference:
  type: constant
  state: 0
  control: [4.905, 4.905]
controller:
  type: finite_horizon_lqr
  Q: [10, 10, 10, 1, 1, 0.07957747154594767]
  R: [[0.1, 0.05], [0.05, 0.1]]
  t0: 0.0
  tf: 10.0
  nominal_interpolation: linear
simulation:
  t_end: 10.0
output:
  dt: 0.1
