# expect: trajopt.ipopt.linear_solver: Ipopt cannot load linear solver 'ma97' in this build
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: direct_transcription
  N: 10
  tf: 1.0
  Q: 0
  R: 1
  x_goal: [3.14, 0]
  ipopt: {linear_solver: ma97}
replay:
  lqr: {Q: 1, R: 1}
