# expect: exceed the closed-loop limit of 1e+08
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
  N: 5000
  dt: 0.01
  nh: 1
  Q: 1
  R: 0.1
simulation:
  t_end: 100
