# expect: measurement.noise_sd: unknown key 'noise_sd' (did you mean 'noise_std'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {noise_sd: 0.01}
simulation: {t_end: 1}
