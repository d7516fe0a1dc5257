# expect: controller.u: missing controls 'u2', 'u3': this key has no default, so a map names every control (u1, u2, u3, u4)
name: bad
plant:
  type: quadcopter
  x0: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]
controller:
  type: constant
  u: {u1: 1, u4: 1}
simulation:
  t_end: 1.0
