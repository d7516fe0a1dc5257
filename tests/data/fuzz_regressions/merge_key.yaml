base: &b {type: pendulum, x0: [0, 0]}
name: m
plant: {<<: *b}
controller: {type: constant, u: 0}
simulation: {t_end: 1}
