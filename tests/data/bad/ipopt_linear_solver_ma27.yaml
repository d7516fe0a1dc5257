# expect: controller.ipopt.linear_solver: Ipopt cannot load linear solver 'ma27' in this build
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  ipopt: {linear_solver: ma27}
simulation: {t_end: 0.2}
