name: h
plant: {type: pendulum, x0: [1e308, -1e308]}
controller: {type: nmpc, method: direct_shooting, N: 2147483647, dt: 1e-308, Q: 1e308, R: [[1e308]]}
simulation: {t0: -1e308, t_end: 1e308}
output: {dt: 5e-324}
