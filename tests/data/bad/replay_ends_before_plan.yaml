# expect: replay_ends_before_plan.yaml:13:10: replay.t_end: expected at least the plan's end t0 + tf = 2 (or 0: the plan's end), found 1.5
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 10
  tf: 2.0
  Q: 1
  R: 1
replay:
  t_end: 1.5
  lqr: {Q: 1, R: 1}
