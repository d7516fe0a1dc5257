# expect: simulation.t_end: expected a number, found 'soon'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: constant
  u: [0.0]
simulation:
  t_end: soon
