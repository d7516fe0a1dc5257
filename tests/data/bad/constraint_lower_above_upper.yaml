# expect: trajopt.constraints[1].lower: lower 2 is above upper 1
name: bad
plant:
  type: planar_quadrotor
  x0: [0, 0, 0, 0, 0, 0]
trajopt:
  N: 10
  tf: 1.0
  Q: 1
  R: 0.1
  constraints:
    - {expr: "x", upper: 3}
    - {expr: "u1 - u2", lower: 2, upper: 1}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
