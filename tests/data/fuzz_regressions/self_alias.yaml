name: &a [*a]
plant: &p {type: *p, x0: *a}
