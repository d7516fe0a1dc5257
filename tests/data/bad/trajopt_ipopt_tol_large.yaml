# expect: trajopt.ipopt.tol: expected a tolerance in [1e-14, 1), found 2
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 10
  tf: 1.0
  Q: 1
  R: 1
  ipopt: {tol: 2}
replay:
  lqr: {Q: 1, R: 1}
