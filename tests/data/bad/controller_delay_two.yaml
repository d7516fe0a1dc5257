# expect: controller.delay: expected 0 or 1 (samples), found 2
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1, delay: 2}
simulation: {t_end: 1}
