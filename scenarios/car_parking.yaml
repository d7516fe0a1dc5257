# Parallel parking of a kinematic car (single-track model, rear-axle
# reference point), the plant written as equations: position (x, y) [m],
# heading psi [rad] and speed v [m/s]; controls acceleration a [m/s^2] and
# front steering angle delta [rad]; wheelbase L = 2.7 m. From rest in the
# driving lane (y = 2.5 m) to rest in the parking space 6 m ahead at the
# curb (y = 0), heading along the road, in 10 s: Hermite-Simpson with the
# curb as a state bound (y >= -0.05 m), the lane's outer edge y <= 4 m,
# |v| <= 2 m/s, |psi| <= 0.8 rad, |a| <= 1.5 m/s^2, |delta| <= 0.6 rad.
name: car_parking
plant:
  type: equations
  states: [x, y, psi, v]
  controls: [a, delta]
  params: {L: 2.7}   # m
  equations:
    x: v*cos(psi)
    y: v*sin(psi)
    psi: v*tan(delta)/L
    v: a
  units: {x: m, y: m, psi: rad, v: m/s, a: m/s^2, delta: rad}
  x0: {x: 0, y: 2.5, psi: 0, v: 0}
trajopt:
  method: hermite_simpson
  N: 50
  tf: 10.0
  Q: 0
  QN: 0
  R: {a: 1, delta: 1}
  x_lower: {y: -0.05, psi: -0.8, v: -2}
  x_upper: {y: 4.0, psi: 0.8, v: 2}
  u_lower: {a: -1.5, delta: -0.6}
  u_upper: {a: 1.5, delta: 0.6}
  x_goal: {x: 6, y: 0, psi: 0, v: 0}
  terminal_state_constraint: true
  state_guess: {type: line}
replay:
  t_end: 12.0
  lqr:
    Q: {x: 10, y: 10, psi: 10, v: 1}
    R: {a: 1, delta: 1}
output:
  dt: 0.05
