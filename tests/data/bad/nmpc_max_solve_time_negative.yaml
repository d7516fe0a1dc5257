# expect: controller.max_solve_time: expected a finite number >= 0 (0 = none), found -0.01
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_transcription
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  max_solve_time: -0.01
simulation: {t_end: 0.2}
