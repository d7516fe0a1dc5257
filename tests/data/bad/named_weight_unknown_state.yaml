# expect: named_weight_unknown_state.yaml:16:5: trajopt.QN.vv: unknown state 'vv' (did you mean 'v'?); expected one of p, v
name: bad
plant:
  type: equations
  states: [p, v]
  controls: [u]
  equations: {p: v, v: u}
  x0: [0, 0]
trajopt:
  tf: 1
  Q: 1
  R: 0.1
  x_goal: {p: 1}
  QN:
    p: 10
    vv: 1
replay:
  lqr: {Q: 1, R: 1}
