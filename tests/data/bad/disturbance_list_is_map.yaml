# expect: disturbances: expected a list of maps, found a map
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances: {on: omega, kind: constant, value: 1}
