# expect: trajopt.sqp.rti: real-time iterations are a controller's
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: hermite_simpson
  N: 10
  tf: 1.0
  R: 1
  x_goal: [1, 0]
  solver: sqp
  sqp: {rti: true}
