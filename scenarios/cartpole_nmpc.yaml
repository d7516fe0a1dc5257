# The cart-pole of cartpole_swingup.yaml under NMPC: Hermite-Simpson over a
# 2 s horizon (N = 40, dt = 0.05 s), from hanging at rest to upright at the
# rail's centre, |F| <= 12 N, |x| <= 1 m: the pole is up (within 0.1 rad) by
# t = 1.5 s, the cart back within 1 cm of the centre by 4 s.
name: cartpole_nmpc
plant:
  type: equations
  states: [x, theta, dx, dtheta]
  controls: [F]
  params: {M: 1.0, m: 0.3, l: 0.5, g: 9.81}   # kg, kg, m, m/s^2
  define:
    s: sin(theta)
    c: cos(theta)
    den: M + m*s^2
  equations:
    x: dx
    theta: dtheta
    dx: (F + m*s*(l*dtheta^2 + g*c)) / den
    dtheta: (-F*c - m*l*dtheta^2*c*s - (M + m)*g*s) / (l*den)
  units: {x: m, theta: rad, dx: m/s, dtheta: rad/s, F: N}
  x0: {x: 0, theta: 0, dx: 0, dtheta: 0}
reference:
  type: constant
  state: {theta: 3.141592653589793}
  control: 0
controller:
  type: nmpc
  method: hermite_simpson
  N: 40
  dt: 0.05
  Q: {x: 1, theta: 10, dx: 0.1, dtheta: 0.1}
  QN: {x: 10, theta: 100, dx: 10, dtheta: 10}
  R: 0.01
  x_lower: {x: -1.0}
  x_upper: {x: 1.0}
  u_lower: {F: -12}
  u_upper: {F: 12}
simulation:
  t_end: 4.0
