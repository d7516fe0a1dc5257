# expect: replay.lqr.desired_file: not used here: the replay's LQR tracks the plan; remove it
name: bad
plant: {type: pendulum, x0: [1, 0]}
trajopt: {tf: 1, Q: 1, R: 1}
replay:
  lqr: {Q: 1, R: 1, desired_file: x.csv}
