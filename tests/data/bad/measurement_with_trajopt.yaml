# expect: measurement: applies to a run's sampled controller; a trajopt has none
name: bad
plant: {type: pendulum, x0: [0, 0]}
trajopt: {tf: 1, Q: 1, R: 1}
replay: {lqr: {Q: 1, R: 1}}
measurement: {noise_std: 0.1}
