# Monte Carlo study (issue 16, item 7): the quadcopter lemniscate NMPC
# (Hermite-Simpson, N = 10, dt = 0.1, as quad_lemniscate_hs.yaml) whose
# controller believes the nominal mass m = 2 kg, while the plant's mass and
# initial x position are drawn per sample. The plant starts on the
# reference's state at t = 0 (written out here, so that one element can be
# varied); the shipped study (README, "Monte Carlo sweeps") runs
#
#   nmpc-sim sweep scenarios/quad_montecarlo.yaml --samples 200 --seed 1 \
#     --vary 'plant.params.m=normal(2,0.1)' --vary 'plant.x0[0]=uniform(1.5,2.5)' -j 2
#
# i.e. mass 2 kg +- 5 % (1 sigma) and x(0) within 0.5 m of the reference.
name: quad_montecarlo
plant:
  type: quadcopter
  params: {m: 2}
  # the lemniscate's state at t = 0 (x, y, z, phi, theta, psi, and rates)
  x0: [2, 0, 0, 0, -0.27593450017416354, 0, 0, 2.3570226039551585, 0, 1.284323726010926, 0, 0]
reference:
  type: flatness
  trajectory: {type: lemniscate, tfac: 1.2}
controller:
  type: nmpc
  method: hermite_simpson
  model: {params: {m: 2}}   # the controller's belief: the nominal mass, whatever the plant's
  N: 10
  dt: 0.1
  Q: 1
  QN: 3
  R: 0.01
  u_lower: 0
  u_upper: 20
  warm_start: shift
simulation:
  t_end: 2.5
