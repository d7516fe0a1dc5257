# expect: controller.ipopt.linear_solver: invalid value 'ma27x' for Ipopt option 'linear_solver' (string); expected ma27 |
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  ipopt: {linear_solver: ma27x}
simulation: {t_end: 0.2}
