# expect: trajopt.constraints[0].expr: column 2 of the expression: unknown name 'xx' (did you mean 'x'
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
    - {expr: "(xx - 1)^2 + y^2", lower: 0.1}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
