# expect: controller.Q[1]: expected a row of 2 numbers (a square matrix), found 1
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: lqr
  Q: [[1, 0], [0]]
  R: 1
simulation:
  t_end: 1.0
