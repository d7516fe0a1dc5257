# expect: controller.constraints[1].expr: 'log(theta - 5)' is not finite at the initial point (x0, t0 = 0): nan
name: bad
plant:
  type: pendulum
  x0: [0.1, 0]
controller:
  type: nmpc
  method: direct_transcription
  N: 10
  dt: 0.05
  Q: 1
  R: 0.1
  constraints:
    - {expr: "theta", upper: 3}
    - {expr: "log(theta - 5)", upper: 3}
simulation:
  t_end: 1.0
