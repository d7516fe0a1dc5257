# expect: reference.trajectory.point: expected a list [x, y, z, psi], found a map (this key has no names)
name: bad
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: hover, point: {x: 1, y: 2, z: 3, psi: 0}}
controller:
  type: open_loop
simulation:
  t_end: 1.0
