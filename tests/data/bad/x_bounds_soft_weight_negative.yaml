# expect: trajopt.x_bounds_soft.weight: expected a number > 0, found -1
name: bad
plant:
  type: planar_quadrotor
  x0: [0, 0, 0, 0, 0, 0]
trajopt:
  N: 10
  tf: 1.0
  Q: 1
  R: 0.1
  x_lower: -1
  x_bounds_soft: {weight: -1}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
