# expect: controller.ipopt.options.mu_innit: unknown Ipopt option 'mu_innit' (did you mean 'mu_init'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: hermite_simpson
  N: 5
  dt: 0.1
  Q: 1
  R: 0.1
  ipopt:
    options: {mu_innit: 0.1}
simulation: {t_end: 0.2}
