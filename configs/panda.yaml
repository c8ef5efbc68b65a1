# The proposed controller (the paper's gains) on the Franka Panda of example-robot-data.
# The seven arm joints are actuated; the two fingers (finger_joint2 mimics finger_joint1)
# are locked half open. Motor constants are chosen, not measured: the UR5 example's 48 V
# motor with a 100:1 gear on every joint.
robot:
  example_robot_data: panda
  joints: [panda_joint1, panda_joint2, panda_joint3, panda_joint4, panda_joint5, panda_joint6, panda_joint7]
  locked: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}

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

trajectory:                       # eq. (31) around the Panda's "ready" posture (inside every limit)
  type: cosine
  amplitude: [0.3, 0.2, -0.3, 0.3, 0.3, 0.3, 0.3]
  period: 28.0
  offset: [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785]

disturbance:
  type: pulse
  amplitude: 2.0
  start: 10.0
  width: 2.0

initial:
  q: [0.04, -0.75, 0.05, -2.3, 0.05, 1.6, 0.8]   # a few centiradians off the reference
  q_dot: 0.0
  Ia: 0.0

simulation:
  duration: 28.0
  control_period: 0.001
  step: 0.0005

metrics:
  steady_after: 5.0

output:
  dir: ../results/panda
