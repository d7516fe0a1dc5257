# expect: simulation.t_end: expected a finite number, found '.inf'
name: bad
plant: {type: pendulum, x0: [1, 0]}
controller: {type: constant, u: [0]}
simulation: {t_end: .inf}
