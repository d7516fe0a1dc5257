# expect: name: expected a non-empty string, found ''
name: !!str
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: [0]}
simulation: {t_end: 1.0}
