# Trajectory optimisation of the planar quadrotor: from hover at the origin
# to hover at (x, y) = (2, 1) m in 3 s with both thrusts in [0, 10] N, then
# its replays (open loop, and under a finite-horizon LQR) over the plan.
# The method is hermite_simpson; the other two run with
#   nmpc-sim trajopt scenarios/planar_quadrotor_trajopt.yaml --set trajopt.method=direct_transcription
# (direct_transcription and direct_shooting hold each control over its
# interval, hermite_simpson interpolates it linearly; the replays use the
# method's own control parameterisation).
name: planar_quadrotor_trajopt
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
  u_lower: 0.0
  u_upper: 10.0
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
