# expect: trajopt.N: expected at most 10000, found 50000
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 50000
  tf: 1.0
  Q: 1
  R: 1
replay:
  lqr: {Q: 1, R: 1}
