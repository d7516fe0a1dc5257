# expect: controller.sqp.hessian: expected one of gauss_newton | exact, found 'bfgs'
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
  sqp: {hessian: bfgs}
simulation: {t_end: 0.2}
