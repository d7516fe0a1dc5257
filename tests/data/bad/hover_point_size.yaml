# expect: reference.trajectory.point: expected 4 numbers
name: bad
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: hover, point: [0, 0, 1]}
controller:
  type: open_loop
simulation:
  t_end: 2.5
