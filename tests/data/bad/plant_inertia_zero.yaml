# expect: plant.params.I_B: expected I_B (moment of inertia, kg m^2) > 0 and <= 1e+06, found 0
name: bad
plant: {type: planar_quadrotor, params: {I_B: 0}, x0: 0}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
