# expect: estimator.process_std: not used: there is no EKF
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {noise_std: 0.01}
estimator: {process_std: 0.01}
simulation: {t_end: 1}
