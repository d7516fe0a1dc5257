# expect: controller.dt: 1e+07 controller samples (t_end - t0 = 1000000 s every 0.1 s) exceed the limit of 1e+06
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
  N: 5
  dt: 0.1
  nh: 2
  Q: 1
  R: 0.1
simulation:
  t_end: 1000000
