# expect: controller.tyep: unknown key 'tyep'
# A misspelt controller type and a misspelt key beside it: both reported.
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmcp
  tyep: nmpc
  method: direct_transcription
  N: 10
  Q: 1
  R: 1
simulation: {t_end: 1}
