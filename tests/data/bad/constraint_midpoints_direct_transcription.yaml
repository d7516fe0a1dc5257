# expect: trajopt.constraints[0].at: direct_transcription has no interval midpoints (at: knots_and_midpoints is hermite_simpson's)
name: bad
plant:
  type: planar_quadrotor
  x0: [0, 0, 0, 0, 0, 0]
trajopt:
  method: direct_transcription
  N: 10
  tf: 1.0
  Q: 1
  R: 0.1
  constraints:
    - {expr: "y", lower: 0, at: knots_and_midpoints}
replay:
  stabilized: false
  lqr: {Q: 1, R: 1}
