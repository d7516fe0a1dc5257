# expect: measurement.states: the EKF needs estimator.process_std (the model's error per sample, scalar or per state; e.g. estimator: {process_std: 0.01}) (the EKF estimates the states measurement.states leaves out)
# expect: :5:
name: bad
plant: {type: pendulum, x0: [1, 0]}
measurement: {states: [theta], noise_std: 0.01}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
simulation: {t_end: 1}
