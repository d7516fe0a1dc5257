# Quadcopter on the figure-eight: the differential-flatness feed-forward
# u_ref(t) applied open loop from x0 = x_ref(0) (the notebooks' tfac = 1.2).
name: quad_lemniscate_feedforward
description: Flatness feed-forward along the lemniscate, open loop, 2.5 s.
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: lemniscate, tfac: 1.2}
controller:
  type: open_loop
  source: reference
simulation:
  t_end: 2.5
  rtol: 1.0e-6
  atol: 1.0e-8
output:
  dt: 0.01
