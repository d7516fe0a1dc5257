# expect: guess_table_missing_column.yaml:13:36: trajopt.state_guess.file:
# expect: bad/tables/controls_only.csv: no column 'theta' (a state guess needs one per state)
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
  state_guess: {type: table, file: tables/controls_only.csv}
replay:
  lqr: {Q: 1, R: 1}
