# expect: YAML syntax error
name: bad
plant: {type: pendulum, x0: [1, 0]
