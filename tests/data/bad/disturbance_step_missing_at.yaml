# expect: disturbances[0].at: required key is missing
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: omega, kind: step, value: 1}
