# expect: disturbances: disturbances act on a run's plant (nmpc-sim run)
name: bad
plant: {type: pendulum, x0: [1, 0]}
trajopt: {tf: 1, Q: 1, R: 1}
disturbances:
  - {on: omega, kind: constant, value: 1}
