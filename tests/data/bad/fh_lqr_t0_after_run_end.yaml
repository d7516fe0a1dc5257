# expect: fh_lqr_t0_after_run_end.yaml:14:7: controller.t0: expected t0 before the run's end t_end = 1 (the window [t0, t_end] is empty), found 5
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference:
  type: constant
  state: 0
  control: 0
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  t0: 5
simulation:
  t_end: 1.0
