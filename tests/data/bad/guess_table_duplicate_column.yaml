# expect: guess_table_duplicate_column.yaml:13:36: trajopt.state_guess.file:
# expect: bad/tables/duplicate_column.csv:1: column 'theta' appears twice (columns 2 and 3)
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
  state_guess: {type: table, file: tables/duplicate_column.csv}
replay:
  lqr: {Q: 1, R: 1}
