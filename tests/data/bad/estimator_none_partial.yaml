# expect: estimator.type: none: the controller needs the whole state, but measurement.states leaves out omega (use ekf, or measure every state)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {states: [theta], noise_std: 0.01}
estimator: {type: none}
simulation: {t_end: 1}
