# expect: disturbances[0].on: unknown state or control 'omgea' (did you mean 'omega'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: omgea, kind: constant, value: 1}
