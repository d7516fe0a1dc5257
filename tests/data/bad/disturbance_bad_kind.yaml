# expect: disturbances[0].kind: expected one of constant | step | sinusoid | random, found 'stepp' (did you mean 'step'?)
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
disturbances:
  - {on: omega, kind: stepp, value: 1, at: 0.5}
