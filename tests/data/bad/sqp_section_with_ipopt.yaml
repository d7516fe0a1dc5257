# expect: controller.sqp: not used here: solver ipopt has no sqp options (set solver: sqp); remove it
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  sqp: {rti: true}
simulation: {t_end: 0.2}
