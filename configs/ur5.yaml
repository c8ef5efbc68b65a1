# The proposed controller (same gains as the paper) on the UR5 of example-robot-data.
# Motor constants are chosen, not measured: a 48 V brushed DC motor with a 100:1 gear on
# every joint (R = 0.6 ohm, L = 1 mH, Km = 0.3 N m/A: 30 N m per ampere at the joint).
# The shoulder and elbow carry up to ~60 N m of gravity torque at the reference below,
# about 2 A, so the voltage stays well inside the limit.
robot:
  example_robot_data: ur5

motors:
  R: 0.6                          # [ohm]
  L: 0.001                        # [H]
  Km: 0.3                         # [N m/A]
  Jm: 0.0002                      # [kg m^2]
  Bm: 0.001                       # [N m s/rad]
  r: 0.01                         # gear ratio [-]
  U_max: 48.0                     # [V]

controller:                       # the paper's gains, unchanged
  type: asmc
  lambda: 10.0
  eta: 0.001
  theta: 750.0
  vartheta: 1.0
  k: 1.0
  omega0: 0.2243994752564138      # pi / 14
  terms: 4

trajectory:                       # eq. (31) around a bent, elbow-up posture (inside every limit)
  type: cosine
  amplitude: [0.3, -0.3, 0.3, -0.3, 0.3, 0.3]
  period: 28.0
  offset: [0.0, -1.2, 1.2, -1.5, -1.57, 0.0]

disturbance:
  type: pulse
  amplitude: 2.0
  start: 10.0
  width: 2.0

initial:
  q: [0.04, -1.15, 1.26, -1.44, -1.52, 0.06]   # a few centiradians off the reference
  q_dot: 0.0
  Ia: 0.0

simulation:
  duration: 28.0
  control_period: 0.001
  step: 0.0005

metrics:
  steady_after: 5.0

output:
  dir: ../results/ur5
