# expect: estimator.P0_std: expected a scalar or 2 numbers (one per state), found 3
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {states: [theta], noise_std: 0.01}
estimator: {process_std: 0.01, P0_std: [0.1, 0.1, 0.1]}
simulation: {t_end: 1}
