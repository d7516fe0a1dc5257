# The LQR of scenarios/planar_quadrotor_lqr_continuous.yaml with the planar
# quadrotor written as equations; a test finds the same closed loop to 1e-9.
name: equations_planar_quadrotor_lqr
plant:
  type: equations
  states: [x, y, theta, dx, dy, dtheta]
  controls: [u1, u2]
  params: {m: 1.0, I_B: 1.0, r: 0.5, g: 9.81}
  define:
    thrust: u1 + u2
  equations:
    x: dx
    y: dy
    theta: dtheta
    dx: -thrust * sin(theta) / m
    dy: thrust * cos(theta) / m - g
    dtheta: r * (u1 - u2) / I_B
  units: {x: m, y: m, theta: rad, dx: m/s, dy: m/s, dtheta: rad/s, u1: N, u2: N}
  x0: [1.5, 1.5, 0.7853981633974483, 0.5, 0.5, 0.5]
controller:
  type: lqr
  mode: continuous
  x_eq: 0
  u_eq: [4.905, 4.905]
  Q: [10, 10, 10, 1, 1, 0.07957747154594767]
  R: [[0.1, 0.05], [0.05, 0.1]]
reference:
  type: constant
  state: 0
  control: [4.905, 4.905]
simulation:
  t_end: 10.0
output:
  dt: 0.1
