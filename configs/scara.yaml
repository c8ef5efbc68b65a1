# The paper's Section V on the shipped SCARA (../urdf/scara.urdf).
# Equation numbers refer to the paper; its misprints and open defaults: docs/errata.md.
robot:
  urdf: ../urdf/scara.urdf        # m1 = 11.94 kg, a1 = 0.33 m, m2 = 37.973 kg, a2 = 0.27 m, m3 = 0.263 kg
  joints: [joint1, joint2, joint3]

motors:                           # eqs. (2)-(3), the same motor on every joint
  R: 1.26                         # [ohm]
  L: 0.001                        # [H]
  Km: 0.26                        # [N m/A]
  Jm: 0.0002                      # [kg m^2]
  Bm: 0.001                       # [N m s/rad]
  r: 0.01                         # gear ratio [-]
  U_max: 40.0                     # |U| <= 40 V

controller:                       # eqs. (9), (12), (14)-(18), (25), (27), (29)
  type: asmc
  lambda: 10.0                    # eq. (9)
  eta: 0.001                      # eq. (29)
  theta: 750.0                    # P_hat law, eq. (23) as corrected (docs/errata.md#erratum-eq-23)
  vartheta: 1.0                   # eq. (27)
  k: 1.0                          # eq. (25)
  omega0: 0.2243994752564138      # pi / 14, x = sin(omega0 t)
  terms: 4                        # m: zeta_0..zeta_4, eq. (14)
  basis: legendre

trajectory:                       # eq. (31): q_d = 0.6 (1 - cos(pi t / 14))
  type: cosine
  amplitude: 0.6
  period: 28.0
  offset: 0.0

disturbance:                      # Fig. 3 "a pulse signal": 2 V on every motor, 10 s to 12 s
  type: pulse
  amplitude: 2.0
  start: 10.0
  width: 2.0

initial:
  q: [0.04, 0.05, 0.06]           # q(0) of Section V
  q_dot: 0.0
  Ia: 0.0

simulation:
  duration: 28.0                  # one period of eq. (31)
  control_period: 0.001           # sampled controller, zero-order hold [s]
  step: 0.0005                    # RK4 step [s]

metrics:
  steady_after: 5.0               # [s]

output:
  dir: ../results/scara

controllers:                      # gains of `voltage-asmc compare` (one block per controller type;
                                  # a missing block falls back to controller: above or the paper)
  smc:                            # eq. (32): U = q_ddot_d + lambda e_dot + Gamma sign(s)
    lambda: 10.0
    gamma: 10.0                   # Gamma_smc >= |Y + d|
  dsmc:                           # eqs. (33)-(34) (docs/errata.md#erratum-eq-33), integrals from 0
    rho1: 30.0
    rho2: 200.0
    b1: 60.0
    b2: 400.0
    L: 10.0                       # L_dsmc
    acceleration: measured        # e_ddot for sigma_2: measured | filtered
    filter_time_constant: 0.002   # [s], used when acceleration: filtered
    anti_windup: false            # the paper does not clamp U_DSMC
