# expect: controller.initial_state: not used here: hermite_simpson has no initial_state option (direct_transcription's); remove it
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller:
  type: nmpc
  method: hermite_simpson
  N: 5
  dt: 0.1
  initial_state: bounds
simulation: {t_end: 0.2}
