# expect: estimator.process_std: required key is missing: the EKF needs estimator.process_std
# expect: (estimator.type is ekf)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
estimator: {type: ekf, P0_std: 0.1}
simulation: {t_end: 1}
