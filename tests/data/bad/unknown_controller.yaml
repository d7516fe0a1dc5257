# expect: expected one of constant | open_loop | nmpc | lqr | finite_horizon_lqr, found 'mpc'
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller:
  type: mpc
  u: [0.0]
simulation:
  t_end: 1.0
