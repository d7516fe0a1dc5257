# expect: trajopt.constraints[0].expr: '1 / x + y' is not finite at the initial point (x0, t0 = 0): inf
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
    - {expr: "1 / x + y", upper: 10}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
