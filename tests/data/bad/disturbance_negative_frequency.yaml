# expect: disturbances[0].frequency: expected a frequency >= 0, found -1
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: omega, kind: sinusoid, amplitude: 1, frequency: -1}
