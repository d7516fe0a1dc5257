# expect: simulation.t_end: expected t_end > t0 = 2 (or 0: the plan's end), found 1
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 10
  tf: 1.0
  Q: 1
  R: 1
simulation:
  t0: 2
  t_end: 1
replay:
  lqr: {Q: 1, R: 1}
