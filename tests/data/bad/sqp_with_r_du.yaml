# expect: controller.R_du: the control-rate weight is not supported by solver sqp
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  solver: sqp
  R_du: 1
simulation: {t_end: 0.2}
