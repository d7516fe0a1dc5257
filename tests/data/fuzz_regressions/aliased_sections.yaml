a: &x [1, 2]
name: *x
plant: &p {type: pendulum, x0: [0, 0]}
controller: *p
simulation: {t_end: 1}
