? [a, b]
: 1
? {c: d}
: 2
name: x
plant: {? [type]: pendulum}
