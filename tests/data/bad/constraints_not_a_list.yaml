# expect: trajopt.constraints: expected a list of maps
name: bad
plant:
  type: planar_quadrotor
  x0: [0, 0, 0, 0, 0, 0]
trajopt:
  N: 10
  tf: 1.0
  Q: 1
  R: 0.1
  constraints: {expr: "x", lower: 0}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
