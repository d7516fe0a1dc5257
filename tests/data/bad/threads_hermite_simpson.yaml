# expect: controller.threads: hermite_simpson evaluates on one thread
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: hermite_simpson
  N: 5
  dt: 0.1
  threads: 2
simulation: {t_end: 0.2}
