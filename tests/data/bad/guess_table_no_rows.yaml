# expect: guess_table_no_rows.yaml:13:36: trajopt.state_guess.file:
# expect: bad/tables/header_only.csv: no data rows (expected at least one)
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
  state_guess: {type: table, file: tables/header_only.csv}
replay:
  lqr: {Q: 1, R: 1}
