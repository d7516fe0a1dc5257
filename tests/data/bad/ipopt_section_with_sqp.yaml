# expect: controller.ipopt: not used here: solver sqp does not run Ipopt; remove it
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
  ipopt: {tol: 1.0e-6}
simulation: {t_end: 0.2}
