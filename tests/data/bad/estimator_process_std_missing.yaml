# expect: estimator: required (the EKF estimates the states measurement.states leaves out): the EKF needs process_std
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {states: [theta], noise_std: 0.01}
simulation: {t_end: 1}
