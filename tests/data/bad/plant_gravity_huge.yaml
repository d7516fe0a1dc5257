# expect: plant.params.g: expected g (gravitational acceleration, m/s^2) >= 0 and <= 1e+06, found 1e+308
name: bad
plant: {type: acrobot, params: {g: 1e308}, x0: [0, 0, 0, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
