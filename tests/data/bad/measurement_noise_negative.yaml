# expect: measurement.noise_std: expected finite standard deviations >= 0, found -0.1
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {states: [theta, omega], noise_std: [0.01, -0.1]}
simulation: {t_end: 1}
