# expect: controller.model: unknown key 'model'
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: constant
  u: 0
  model: {params: {m: 2}}
simulation: {t_end: 1}
