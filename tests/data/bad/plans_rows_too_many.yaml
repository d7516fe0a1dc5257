# expect: output.plans: plans.csv would have 1e+07 rows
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
  N: 999
  dt: 0.001
  nh: 2
  Q: 1
  R: 0.1
simulation:
  t_end: 10
output:
  plans: true
