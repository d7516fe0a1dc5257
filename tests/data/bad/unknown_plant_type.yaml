# expect: expected one of quadcopter | acrobot | pendulum | planar_quadrotor | equations, found 'pendulm' (did you mean 'pendulum'?)
name: bad
plant:
  type: pendulm
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
