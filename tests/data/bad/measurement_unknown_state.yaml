# expect: measurement.states[1]: unknown state 'omgea' (did you mean 'omega'?); expected one of theta, omega
# expect: :9:
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement:
  states:
    - theta
    - omgea
simulation: {t_end: 1}
