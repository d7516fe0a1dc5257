# expect: guess_table_missing_file.yaml:13:36: trajopt.state_guess.file:
# expect: bad/tables/no_such_file.csv: cannot open file (No such file or directory)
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
  state_guess: {type: table, file: tables/no_such_file.csv}
replay:
  lqr: {Q: 1, R: 1}
