# Gain tuning of the proposed controller (ASMC) on the paper's SCARA: configs/scara.yaml
# (the paper's Section V, unchanged) plus a tune: section. The paper tunes its
# gains by hand (Section VI); this searches lambda, theta, k and eta with Optuna (TPE) on
# 14 s runs (the initial transient and the 2 V disturbance pulse of 10 s to 12 s):
#
#   voltage-asmc tune configs/tune-scara.yaml --jobs 2            # 40 trials of 14 s runs
#   voltage-asmc simulate results/scara-tune/best.yaml            # the tuned gains, 28 s
#
# Cost and normalisation: see docs/tuning.md (trial 0 is the paper's gains, cost 1.4).
base: scara.yaml                  # the paper's Section V, unchanged

tune:
  params:                         # controller.<gain>: range of the search
    controller.lambda: {low: 1.0, high: 50.0, log: true}     # eq. (9) [1/s]
    controller.theta: {low: 10.0, high: 10000.0, log: true}  # P_hat law (docs/errata.md#erratum-eq-23)
    controller.k: {low: 0.1, high: 20.0, log: true}          # eq. (25)
    controller.eta: {low: 0.00001, high: 1.0, log: true}     # eq. (29)
  weights:                        # of the terms normalised by the paper's gains (=1 there)
    iae: 1.0
    effort: 0.2
    chattering: 0.2
  trials: 40                      # the paper's gains included
  seed: 0
  startup_trials: 10              # random trials before TPE models the cost
  duration: 14.0                  # [s] per tuning run (simulation.duration stays 28 s)
