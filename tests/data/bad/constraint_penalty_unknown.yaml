# expect: trajopt.constraints[0].soft.penalty: expected one of l1 | l2, found 'l3'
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
    - {expr: "y", lower: 0, soft: {weight: 1, penalty: l3}}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
