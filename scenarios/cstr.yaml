# A continuous stirred-tank reactor with an exothermic first-order reaction
# A -> B and a cooling jacket (the textbook CSTR of Seborg et al. and of
# Henson & Seborg), the plant written as equations. Time is in minutes.
# States: the concentration of A, C_A [mol/L], and the reactor temperature
# T [K]; control: the coolant temperature T_c [K]. Feed q = 100 L/min at
# C_Af = 1 mol/L and T_f = 350 K into V = 100 L; k0 = 7.2e10 1/min,
# E/R = 8750 K, heat of reaction -5e4 J/mol, rho = 1000 g/L,
# C_p = 0.239 J/(g K), UA = 5e4 J/(min K).
#
# NMPC (direct transcription, dt = 0.05 min, N = 20) takes the reactor from
# the open-loop unstable operating point C_A = 0.5 mol/L, T = 350 K
# (T_c = 300 K) to the higher conversion C_A = 0.25 mol/L (T = 366.09 K,
# T_c = 298.8 K at steady state), with the safety limit T <= 368 K as a
# state bound: pushed hard on C_A, the controller rides the limit on the
# way and settles below it. The coolant (a chilled brine) is held to
# 250 K <= T_c <= 320 K; with T_c >= 280 K the limit cannot be kept: the
# solves report Infeasible_Problem_Detected.
name: cstr
plant:
  type: equations
  states: [C_A, T]
  controls: [T_c]
  params:
    q: 100          # L/min
    V: 100          # L
    C_Af: 1.0       # mol/L
    T_f: 350        # K
    k0: 7.2e10      # 1/min
    E_R: 8750       # K
    dH: -5.0e4      # J/mol
    rho: 1000       # g/L
    C_p: 0.239      # J/(g K)
    UA: 5.0e4       # J/(min K)
  define:
    r: k0*exp(-E_R/T)*C_A      # reaction rate, mol/(L min)
  equations:
    C_A: q/V*(C_Af - C_A) - r
    T: q/V*(T_f - T) - dH/(rho*C_p)*r + UA/(V*rho*C_p)*(T_c - T)
  units: {C_A: mol/L, T: K, T_c: K}
  x0: {C_A: 0.5, T: 350}
reference:
  type: constant
  state: {C_A: 0.25, T: 366.09}
  control: {T_c: 298.8}
controller:
  type: nmpc
  method: direct_transcription
  N: 20
  dt: 0.05
  Q: {C_A: 1000, T: 0}
  R: 0.001
  x_upper: {T: 368}
  u_lower: {T_c: 250}
  u_upper: {T_c: 320}
simulation:
  t_end: 3.0
