# expect: controller.threads: not used here: hermite_simpson evaluates on one thread
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: hermite_simpson
  threads: 1
  Q: 1
  R: 1
simulation: {t_end: 1}
