# expect: estimator.type: expected one of auto | ekf | none, found 'ekff' (did you mean 'ekf'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
estimator: {type: ekff, process_std: 0.01}
simulation: {t_end: 1}
