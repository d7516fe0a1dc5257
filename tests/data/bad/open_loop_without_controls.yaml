# expect: open_loop needs a reference with a control part
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: open_loop
simulation:
  t_end: 1.0
