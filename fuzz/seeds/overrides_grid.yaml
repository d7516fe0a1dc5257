name: seed_grid
plant: {type: pendulum, x0: [1.0, 0.0]}
reference: {type: constant, state: 0, control: 0}
controller: {type: nmpc, method: direct_transcription, N: 5, dt: 0.1, Q: 1, R: 0.1}
simulation: {t_end: 0.2}
--set controller.ipopt.tol=1e-6
--grid controller.method=direct_transcription,direct_shooting,hermite_simpson
--grid controller.dt=0.05,0.1
