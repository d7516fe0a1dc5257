# expect: trajopt.state_guess.values[1]: expected 2 numbers (one per state), found 3
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  N: 10
  tf: 1.0
  Q: 0
  R: 1
  state_guess:
    type: waypoints
    times: [0, 1]
    values: [[0, 0], [1, 2, 3]]
