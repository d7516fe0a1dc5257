# The acrobot notebook's free swing: no torque, released from a small angle.
name: acrobot_free_swing
description: Acrobot free swing from [pi/16, pi/16, 0, 0] with zero torque (notebook configuration).
plant:
  type: acrobot
  params: {m1: 1.0, m2: 1.0, l1: 1.0, lc1: 0.5, lc2: 1.0, I1: 0.333, I2: 1.33, g: 9.81}
  x0: [0.19634954084936207, 0.19634954084936207, 0.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 4.0
output:
  dt: 0.01
