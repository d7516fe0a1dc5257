# expect: disturbances[0]: expected a map, found 'omega'
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - omega
