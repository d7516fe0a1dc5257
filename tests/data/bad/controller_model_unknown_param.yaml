# expect: controller.model.params: unknown parameter 'mass' for plant 'pendulum'
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  Q: 1
  R: 1
  model: {params: {mass: 2}}
simulation: {t_end: 1}
