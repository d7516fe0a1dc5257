# expect: data row 2 (t = 1): expected Q positive semidefinite and R positive definite
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: 0, control: 0}
simulation: {t_end: 1}
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  weights_file: tables/fh_weights_negative_r.csv
