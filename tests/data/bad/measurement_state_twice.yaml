# expect: measurement.states[1]: state 'theta' is measured twice
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {states: [theta, theta]}
estimator: {process_std: 0.01}
simulation: {t_end: 1}
