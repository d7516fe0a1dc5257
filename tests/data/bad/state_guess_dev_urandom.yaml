# expect: state_guess_dev_urandom.yaml:12:36: trajopt.state_guess.file: /dev/urandom: expected a regular file, found a character device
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
  state_guess: {type: table, file: /dev/urandom}
replay:
  lqr: {Q: 1, R: 1}
