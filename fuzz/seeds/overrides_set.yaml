name: seed_set
plant: {type: pendulum, x0: [1.0, 0.0]}
reference: {type: constant, state: 0, control: 0}
controller: {type: nmpc, method: direct_transcription, N: 5, dt: 0.1, Q: 1, R: 0.1}
simulation: {t_end: 0.2}
--set controller.N=8
--set plant.x0=[0.5, 0]
--set simulation.t_end=
