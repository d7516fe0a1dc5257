# expect: controller.model: expected a model with the plant's states [theta, omega], found [q1, q2, dq1, dq2]
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  Q: 1
  R: 1
  model: {type: acrobot}
simulation: {t_end: 1}
