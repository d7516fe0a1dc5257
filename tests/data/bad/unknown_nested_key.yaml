# expect: simulation.rtoll: unknown key 'rtoll' (did you mean 'rtol'?)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: 1.0
  rtoll: 1e-6
