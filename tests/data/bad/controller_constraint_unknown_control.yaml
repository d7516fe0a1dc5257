# expect: controller.constraints[0].expr: column 1 of the expression: unknown name 'tua' (did you mean 'tau'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: nmpc
  method: direct_shooting
  N: 5
  Q: 1
  R: 0.1
  R_du: 1
  constraints:
    - {expr: "tua - theta", upper: 2}
simulation:
  t_end: 0.2
