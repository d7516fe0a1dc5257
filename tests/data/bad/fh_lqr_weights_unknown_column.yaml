# expect: unknown column 'R_tauu' (did you mean 'R_tau'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: 0, control: 0}
simulation: {t_end: 1}
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  weights_file: tables/fh_weights_unknown_column.csv
