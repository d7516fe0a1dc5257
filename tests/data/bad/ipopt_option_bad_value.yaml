# expect: trajopt.ipopt.options.max_soc: invalid value 2.5 for Ipopt option 'max_soc' (integer)
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: hermite_simpson
  N: 10
  tf: 1.0
  x_goal: [3.14159, 0]
  Q: 1
  R: 0.1
  ipopt:
    options: {max_soc: 2.5}
replay:
  lqr: {Q: 1, R: 1}
