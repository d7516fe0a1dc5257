# expect: trajopt.constraints: path constraints are not supported by solver sqp
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: hermite_simpson
  N: 10
  tf: 1.0
  R: 1
  x_goal: [1, 0]
  constraints:
    - {expr: "theta", upper: 2}
  solver: sqp
