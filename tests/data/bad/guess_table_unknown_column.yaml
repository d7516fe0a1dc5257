# expect: guess_table_unknown_column.yaml:13:38: trajopt.control_guess.file:
# expect: bad/tables/unknown_column.csv: unknown column 'tau_' (did you mean 'tau'?)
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
  control_guess: {type: table, file: tables/unknown_column.csv}
replay:
  lqr: {Q: 1, R: 1}
