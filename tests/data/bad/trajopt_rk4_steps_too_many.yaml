# expect: trajopt.nh: N x nh = 5000 x 500 = 2.5e+06 RK4 steps
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: direct_transcription
  N: 5000
  tf: 1.0
  Q: 1
  R: 1
  nh: 500
replay:
  lqr: {Q: 1, R: 1}
