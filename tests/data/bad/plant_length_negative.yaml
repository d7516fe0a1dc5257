# expect: plant.params.L: expected L (rod length, m) > 0 and <= 1e+06, found -1
name: bad
plant: {type: pendulum, params: {L: -1}, x0: [0, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
