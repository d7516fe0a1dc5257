# expect: trajopt.terminal_state_constraint: not used here: direct_shooting has no terminal state constraint (use QN); remove it
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: direct_shooting
  N: 10
  tf: 1.0
  Q: 0
  R: 1
  x_goal: [3.14, 0]
  terminal_state_constraint: true
