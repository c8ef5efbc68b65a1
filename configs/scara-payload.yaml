# configs/scara.yaml (the paper's Section V) with a 2 kg point payload fixed to the quill
# (link3) at t = 14 s, the top of the reference. The plant's model changes; the
# controllers do not know. metrics.steady_after = 14 s makes rms_error_steady and
# max_abs_error_steady the figures after the event.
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

controller:                       # eqs. (9), (12), (14)-(18), (25), (27), (29), erratum 2
  type: asmc
  lambda: 10.0                    # eq. (9)
  eta: 0.001                      # eq. (29)
  theta: 750.0                    # P_hat law (erratum 2 of eq. 23)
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

plant:
  payload:                        # added to the plant's Pinocchio model at t = 14 s
    link: link3                   # the quill (prismatic joint3's body)
    mass: 2.0                     # [kg], ~7.6x the quill's 0.263 kg
    time: 14.0                    # [s]
    com: [0.0, 0.0, 0.0]          # [m] in link3's frame (a point mass at its origin)
    inertia: [0.0, 0.0, 0.0]      # [kg m^2] about its COM

simulation:
  duration: 28.0                  # one period of eq. (31)
  control_period: 0.001           # sampled controller, zero-order hold [s]
  step: 0.0005                    # RK4 step [s]

metrics:
  steady_after: 14.0              # [s]: the "steady" metrics are those after the payload event

output:
  dir: ../results/scara-payload

controllers:                      # gains of `voltage-asmc compare` (one block per controller type;
                                  # a missing block falls back to controller: above or the paper)
  smc:                            # eq. (32): U = q_ddot_d + lambda e_dot + Gamma sign(s)
    lambda: 10.0
    gamma: 10.0                   # Gamma_smc >= |Y + d|
  dsmc:                           # eqs. (33)-(34), erratum 4 (q_dddot_d), all integrals from zero
    rho1: 30.0
    rho2: 200.0
    b1: 60.0
    b2: 400.0
    L: 10.0                       # L_dsmc
    acceleration: measured        # e_ddot for sigma_2: measured | filtered
    filter_time_constant: 0.002   # [s], used when acceleration: filtered
    anti_windup: false            # the paper does not clamp U_DSMC
