# expect: measurement: needs a sampled controller (nmpc, or lqr with mode: discrete); controller.type lqr with mode: continuous is continuous
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, Q: 1, R: 1}
measurement: {noise_std: 0.01}
simulation: {t_end: 1}
