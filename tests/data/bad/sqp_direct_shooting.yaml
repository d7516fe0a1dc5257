# expect: controller.solver: solver sqp supports method direct_transcription, hermite_simpson only, found method direct_shooting; use solver: ipopt
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: direct_shooting
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  solver: sqp
simulation: {t_end: 0.2}
