# The quadcopter written as equations (ZYX Euler angles; W^-1 and its rate
# as in models/quadcopter.h), recovering hover from an offset under
# Hermite-Simpson NMPC; a test runs the built-in quadcopter on the same
# scenario and finds the same closed loop to 1e-9.
name: equations_quadcopter_hover
plant:
  type: equations
  states: [x, y, z, phi, theta, psi, dx, dy, dz, dphi, dtheta, dpsi]
  controls: [u1, u2, u3, u4]
  params: {Ixx: 1.0, Iyy: 1.0, Izz: 2.0, k: 1.0, b: 0.5, l: 0.3333333333333333, m: 2.0, g: 9.81}
  define:
    cphi: cos(phi)
    sphi: sin(phi)
    cth: cos(theta)
    sth: sin(theta)
    cpsi: cos(psi)
    spsi: sin(psi)
    tth: sth / cth
    thrust: k * (u1 + u2 + u3 + u4)
    r02: cpsi * sth * cphi + spsi * sphi
    r12: spsi * sth * cphi - cpsi * sphi
    r22: cth * cphi
    nu_p: dphi - sth * dpsi
    nu_q: cphi * dtheta + cth * sphi * dpsi
    nu_r: -sphi * dtheta + cth * cphi * dpsi
    tau_x: l * k * (u4 - u2)
    tau_y: l * k * (u3 - u1)
    tau_z: b * (-u1 + u2 - u3 + u4)
    Inu_x: Ixx * nu_p
    Inu_y: Iyy * nu_q
    Inu_z: Izz * nu_r
    dnu_p: (tau_x - (nu_q * Inu_z - nu_r * Inu_y)) / Ixx
    dnu_q: (tau_y - (nu_r * Inu_x - nu_p * Inu_z)) / Iyy
    dnu_r: (tau_z - (nu_p * Inu_y - nu_q * Inu_x)) / Izz
    wi01: sphi * tth
    wi02: cphi * tth
    wi21: sphi / cth
    wi22: cphi / cth
    c2: cth * cth
    dwi01: dphi * cphi * tth + dtheta * sphi / c2
    dwi02: -dphi * sphi * tth + dtheta * cphi / c2
    dwi11: -dphi * sphi
    dwi12: -dphi * cphi
    dwi21: dphi * cphi / cth + dtheta * sphi * tth / cth
    dwi22: -dphi * sphi / cth + dtheta * cphi * tth / cth
  equations:
    x: dx
    y: dy
    z: dz
    phi: dphi
    theta: dtheta
    psi: dpsi
    dx: r02 * thrust / m
    dy: r12 * thrust / m
    dz: r22 * thrust / m - g
    dphi: dwi01 * nu_q + dwi02 * nu_r + dnu_p + wi01 * dnu_q + wi02 * dnu_r
    dtheta: dwi11 * nu_q + dwi12 * nu_r + cphi * dnu_q - sphi * dnu_r
    dpsi: dwi21 * nu_q + dwi22 * nu_r + wi21 * dnu_q + wi22 * dnu_r
  units: {x: m, y: m, z: m, phi: rad, theta: rad, psi: rad, dx: m/s, dy: m/s, dz: m/s,
          dphi: rad/s, dtheta: rad/s, dpsi: rad/s, u1: rad^2/s^2, u2: rad^2/s^2,
          u3: rad^2/s^2, u4: rad^2/s^2}
  x0: [0.5, -0.3, 0.2, 0.1, -0.1, 0.2, 0, 0, 0, 0, 0, 0]
reference:
  type: constant
  state: 0
  control: 4.905
controller:
  type: nmpc
  method: hermite_simpson
  N: 10
  dt: 0.1
  Q: 1
  QN: 3
  R: 0.01
  u_lower: 0
  u_upper: 20
  warm_start: shift
simulation:
  t_end: 1.0
