# expect: (document): a second YAML document
name: bad
plant:
  type: pendulum
  x0: [1.0, 0.0]
controller: {type: constant, u: 0}
simulation:
  t_end: 1.0
...
---
simulation: {t_end: 5}
