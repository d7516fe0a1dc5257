# expect: trajopt.solver: solver sqp supports method direct_transcription, hermite_simpson only, found method direct_shooting; use solver: ipopt
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt:
  method: direct_shooting
  N: 10
  tf: 1.0
  R: 1
  x_goal: [1, 0]
  solver: sqp
