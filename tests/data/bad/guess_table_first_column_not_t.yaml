# expect: guess_table_first_column_not_t.yaml:13:38: trajopt.control_guess.file:
# expect: bad/tables/no_time_column.csv: expected the first column to be 't', found 'tau'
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
  control_guess: {type: table, file: tables/no_time_column.csv}
replay:
  lqr: {Q: 1, R: 1}
