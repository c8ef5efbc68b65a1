# Robustness to the disturbance d of eq. (3) (Fig. 3: a rectangular voltage pulse on
# every motor, 10 s to 12 s) on the paper's SCARA: the proposed controller (asmc) and
# the two baselines of Section V, SMC (eq. 32) and DSMC (eqs. 33-34), each with its
# own gains (a run of another controller type than the base's uses the base's
# `controllers:` block for that type, else that controller's defaults, the paper's).
# 5 amplitudes x 3 controllers = 15 runs of 28 s.
#
#   voltage-asmc sweep configs/sweep-disturbance.yaml            # all cores
#   voltage-asmc sweep configs/sweep-disturbance.yaml --resume   # after an interruption
base: scara.yaml
out: ../results/sweep-disturbance
grid:
  disturbance.amplitude: [0, 2, 5, 10, 20]   # pulse height [V]
  controller.type: [asmc, smc, dsmc]
