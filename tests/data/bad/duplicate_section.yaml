# expect: duplicate_section.yaml:7:1: controller: duplicate key 'controller' (first written at line 6, column 1)
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
controller: {type: constant, u: 1}
simulation:
  t_end: 1.0
