# expect: nmpc_dt_longer_than_run.yaml:13:7: controller.dt: expected a sample period of at most the run's length t_end - t0 = 0.2 s, found 100
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: constant
  state: 0
  control: 0
controller:
  type: nmpc
  method: direct_transcription
  dt: 100
  N: 5
  Q: 1
  R: 0.1
simulation:
  t_end: 0.2
