# expect: expected every state column or none and every control column or none (not neither), found 1 of 2 states
name: bad
plant: {type: pendulum, x0: [1, 0]}
reference: {type: constant, state: 0, control: 0}
simulation: {t_end: 1}
controller:
  type: finite_horizon_lqr
  Q: 1
  R: 1
  desired_file: tables/fh_desired_partial.csv
