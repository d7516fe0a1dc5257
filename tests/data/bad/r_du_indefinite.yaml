# expect: trajopt.R_du: expected a symmetric positive semidefinite matrix
name: bad
plant:
  type: planar_quadrotor
  x0: [0, 0, 0, 0, 0, 0]
trajopt:
  N: 10
  tf: 1.0
  Q: 1
  R: 0.1
  R_du: [1, -2]
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
