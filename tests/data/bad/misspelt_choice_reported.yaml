# expect: controller.type: expected one of constant | open_loop | nmpc | lqr | finite_horizon_lqr, found 'nmcp' (did you mean 'nmpc'?)
# The other error in this file (reference.flie) is reported too (see the
# corpus test's every-error check); keys of any controller type are known.
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: [0, 0], flie: x.csv}
controller:
  type: nmcp
  method: direct_transcription
  N: 10
  Q: 1
  R: 1
  u: 0
simulation: {t_end: 1}
