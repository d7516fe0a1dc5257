# expect: trajopt_replay_rows_too_many.yaml:9:7: trajopt.tf: 2e+06 output rows exceed the limit of 1e+06 (t_end - t0 = 20000 s every 0.01 s)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 10
  tf: 20000
  Q: 1
  R: 1
replay:
  lqr: {Q: 1, R: 1}
