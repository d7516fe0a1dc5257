# expect: disturbances[0].on: expected a state index 0 to 1, found 2
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: 2, kind: constant, value: 1}
