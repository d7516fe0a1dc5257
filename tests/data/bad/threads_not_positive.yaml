# expect: controller.threads: expected an integer > 0, found 0
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  threads: 0
simulation: {t_end: 0.2}
