# expect: controller.nh: not used here: hermite_simpson has no RK4 substeps; remove it
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: hermite_simpson
  nh: 2
  Q: 1
  R: 1
simulation: {t_end: 1}
