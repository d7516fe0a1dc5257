# expect: controller.ipopt.options.acceptable_tol: expected a finite number, found 'inf'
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
  ipopt:
    options: {acceptable_tol: inf}
simulation:
  t_end: 0.2
