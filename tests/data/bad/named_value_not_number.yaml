# expect: named_value_not_number.yaml:13:18: controller.u_upper.tau: expected a number, found 'big'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
reference: {type: constant, state: 0, control: 0}
controller:
  type: nmpc
  method: direct_shooting
  N: 5
  Q: 1
  R: 0.1
  u_upper: {tau: big}
simulation:
  t_end: 0.2
