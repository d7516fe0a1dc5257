# expect: guess_table_times_backwards.yaml:13:38: trajopt.control_guess.file:
# expect: bad/tables/times_backwards.csv: times must increase strictly (data row 3: t = 0.25 after 0.5)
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
  control_guess: {type: table, file: tables/times_backwards.csv}
replay:
  lqr: {Q: 1, R: 1}
