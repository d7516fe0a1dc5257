# expect: controller.on_failure: expected one of fallback | use_iterate, found 'use_iterates' (did you mean 'use_iterate'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  on_failure: use_iterates
simulation: {t_end: 0.2}
