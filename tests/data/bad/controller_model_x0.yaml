# expect: controller.model.x0: unknown key 'x0'
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  Q: 1
  R: 1
  model: {params: {m: 2}, x0: [0, 0]}
simulation: {t_end: 1}
