# expect: controller.u_rate_max: expected rates > 0 (.inf = none), found 0
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  Q: 1
  R: 1
  u_rate_max: 0
simulation: {t_end: 1}
