# expect: lqr_discrete_dt_longer_than_run.yaml:11:7: controller.dt: expected a sample period of at most the run's length t_end - t0 = 1 s, found 5
name: bad
plant:
  type: pendulum
  x0: [0.1, 0.0]
controller:
  type: lqr
  mode: discrete
  Q: 1
  R: 1
  dt: 5
simulation:
  t_end: 1.0
