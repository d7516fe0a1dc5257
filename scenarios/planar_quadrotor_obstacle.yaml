# Trajectory optimisation of the planar quadrotor past an obstacle: from
# hover at the origin to hover at (x, y) = (2, 1) m in 3 s, keeping out of
# the disc of radius 0.35 m centred at (1.0, 0.6) m, which lies across the
# straight line between the two. The path constraint
#   (x - 1.0)^2 + (y - 0.6)^2 >= 0.35^2
# is imposed at every knot k = 1..N (it reads no control); scripts/plot.py
# draws its boundary on the x-y plot. Any method:
#   nmpc-sim trajopt scenarios/planar_quadrotor_obstacle.yaml --set trajopt.method=direct_shooting
name: planar_quadrotor_obstacle
plant:
  type: planar_quadrotor
  x0: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
trajopt:
  method: hermite_simpson
  N: 30
  tf: 3.0
  Q: 0
  QN: 1000
  R: 0.01
  R_du: 0.1
  u_lower: 0.0
  u_upper: 10.0
  constraints:
    - {expr: "(x - 1.0)^2 + (y - 0.6)^2", lower: 0.1225}
  x_goal: [2.0, 1.0, 0.0, 0.0, 0.0, 0.0]
  u_goal: [4.905, 4.905]
  state_guess: {type: line}
  control_guess: {type: constant, value: [4.905, 4.905]}
replay:
  open_loop: true
  stabilized: true
  lqr:
    Q: [10, 10, 10, 1, 1, 1]
    R: 0.1
output:
  dt: 0.01
