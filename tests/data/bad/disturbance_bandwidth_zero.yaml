# expect: disturbances[0].bandwidth: expected a bandwidth > 0, found 0
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: omega, kind: random, std: 1, bandwidth: 0}
