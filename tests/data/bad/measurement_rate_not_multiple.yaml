# expect: measurement.rate: expected a rate whose period 1/rate is an integer multiple of the controller's sample period 0.1 s (1/rate = 0.142857 s is 1.42857 periods
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: lqr, mode: discrete, dt: 0.1, Q: 1, R: 1}
measurement: {rate: 7}
simulation: {t_end: 1}
