# expect: controller.sqp.tol: expected a finite number > 0, found 0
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
  sqp: {tol: 0}
simulation: {t_end: 0.2}
