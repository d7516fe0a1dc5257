# The reference's LQR test (spec 7.2): planar quadrotor from
# [1.5, 1.5, pi/4, 0.5, 0.5, 0.5] back to hover in 10 s, continuous-time LQR.
name: planar_quadrotor_lqr_continuous
plant:
  type: planar_quadrotor
  x0: [1.5, 1.5, 0.7853981633974483, 0.5, 0.5, 0.5]
controller:
  type: lqr
  mode: continuous
  x_eq: 0
  u_eq: [4.905, 4.905]
  Q: [10, 10, 10, 1, 1, 0.07957747154594767]
  R: [[0.1, 0.05], [0.05, 0.1]]
reference:
  type: constant
  state: 0
  control: [4.905, 4.905]
simulation:
  t_end: 10.0
output:
  dt: 0.1
