# expect: replay_t_end_rows_too_many.yaml:14:10: replay.t_end: 1e+07 output rows exceed the limit of 1e+06 (t_end - t0 = 100000 s every 0.01 s)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 10
  tf: 2.0
  Q: 1
  R: 1
replay:
  lqr: {Q: 1, R: 1}
  t_end: 100000
