# expect: control_guess_directory.yaml:13:38: trajopt.control_guess.file:
# expect: bad/tables/: expected a regular file, found a directory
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
  control_guess: {type: table, file: tables/}
replay:
  lqr: {Q: 1, R: 1}
