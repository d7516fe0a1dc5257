# expect: plant.params.m: expected m (mass, kg) > 0 and <= 1e+06, found 0
name: bad
plant: {type: quadcopter, params: {m: 0}, x0: 0}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
