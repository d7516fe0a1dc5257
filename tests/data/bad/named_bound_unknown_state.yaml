# expect: named_bound_unknown_state.yaml:14:5: controller.x_upper.thta: unknown state 'thta' (did you mean 'theta'?); expected one of theta, omega
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference: {type: constant, state: 0, control: 0}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  Q: 1
  R: 0.1
  x_upper:
    thta: 3.2
    omega: 8
simulation:
  t_end: 0.2
