# expect: found 'lemniskate' (did you mean 'lemniscate'?)
name: bad
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: lemniskate, tfac: 1.2}
controller:
  type: open_loop
simulation:
  t_end: 2.5
