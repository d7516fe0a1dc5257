# expect: trajopt.sqp: not used here: solver ipopt has no sqp options (set solver: sqp)
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: hermite_simpson
  N: 10
  tf: 1.0
  R: 1
  x_goal: [1, 0]
  sqp: {hessian: exact}
