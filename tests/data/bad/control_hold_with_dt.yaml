# expect: controller.control_hold: not used here: direct_transcription holds each control over its interval
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  control_hold: linear
  Q: 1
  R: 1
simulation: {t_end: 1}
