# expect: measurement.noise_std: expected a scalar or 1 numbers (one per measured state), found 2
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {states: [theta], noise_std: [0.01, 0.1]}
estimator: {process_std: 0.01}
simulation: {t_end: 1}
