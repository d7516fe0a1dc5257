# expect: disturbances[1].std: expected a std >= 0, found -0.5
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: omega, kind: constant, value: 1}
  - {on: tau, kind: random, std: -0.5, bandwidth: 2}
