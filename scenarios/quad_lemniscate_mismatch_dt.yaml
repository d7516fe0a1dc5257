# Model mismatch and wind on the lemniscate (issue 16, item 7): the
# quad_lemniscate_dt loop, but the controller believes the quadcopter weighs
# 2.2 kg (10 % more than the plant's 2 kg; its flatness feed-forward is the
# model's too), and a wind gust acts on the plant only: from t = 1.05 s a
# steady 1 N along x (0.5 m/s^2 on dx: force / mass), and a band-limited
# random 0.3 m/s^2 (std, up to 1 Hz) on dy, seeded by simulation.seed.
# Compare its tracking RMSE with quad_lemniscate_dt.yaml's (the ideal loop).
name: quad_lemniscate_mismatch_dt
plant:
  type: quadcopter
  x0: reference
reference:
  type: flatness
  trajectory: {type: lemniscate, tfac: 1.2}
controller:
  type: nmpc
  method: direct_transcription
  N: 10
  dt: 0.1
  nh: 2
  Q: 1
  QN: 3
  R: 0.01
  u_lower: 0
  u_upper: 20
  warm_start: shift
  model:
    params: {m: 2.2}
disturbances:
  - {on: dx, kind: step, value: 0.5, at: 1.05}
  - {on: dy, kind: random, std: 0.3, bandwidth: 1.0}
simulation:
  t_end: 2.5
  seed: 1
