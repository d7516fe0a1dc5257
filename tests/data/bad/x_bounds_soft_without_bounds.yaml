# expect: trajopt.x_bounds_soft: softens nothing
name: bad
plant:
  type: planar_quadrotor
  x0: [0, 0, 0, 0, 0, 0]
trajopt:
  N: 10
  tf: 1.0
  Q: 1
  R: 0.1
  x_bounds_soft: {weight: 10}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
