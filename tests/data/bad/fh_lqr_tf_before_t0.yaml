# expect: fh_lqr_tf_before_t0.yaml:15:7: controller.tf: expected tf > t0 = 2 (or 0: the run's end), found 1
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
  t0: 2
  tf: 1
simulation:
  t_end: 3.0
