# expect: controller.delay: unknown key 'delay'
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0, delay: 1}
simulation: {t_end: 1}
