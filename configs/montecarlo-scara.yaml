# Monte Carlo robustness study on the paper's SCARA: 100 plants that differ from the
# URDF and from the nominal motor, the same 100 for the proposed controller (asmc) and
# DSMC (eqs. 33-34). The controllers are model-free: only the simulated plant changes.
#
# - plant.mass_scale: +-20 % per link (mass and rotational inertia of the body each
#   joint moves, as a denser or lighter link; see voltage_asmc.perturbation);
# - motor constants R, L, Km, Jm, Bm of eqs. (2)-(3): +-10 % of configs/scara.yaml's
#   values, drawn per joint (size: 3). The gear ratio r and U_max are not perturbed.
#
# Draws: numpy Generator(PCG64(seed)), keys in sorted order, all 100 samples of a key
# at once; the same seed gives the same plants on any machine and any number of
# workers. 2 controllers x 100 samples = 200 runs of 28 s.
#
#   voltage-asmc sweep configs/montecarlo-scara.yaml --metric rms_error_steady
base: scara.yaml
out: ../results/montecarlo-scara
grid:
  controller.type: [asmc, dsmc]
random:
  samples: 100
  seed: 20240521
  plant.mass_scale: {uniform: [0.8, 1.2], size: 3}
  motors.R:  {uniform: [1.134, 1.386], size: 3}       # 1.26 ohm +-10 %
  motors.L:  {uniform: [0.0009, 0.0011], size: 3}     # 1 mH +-10 %
  motors.Km: {uniform: [0.234, 0.286], size: 3}       # 0.26 N m/A +-10 %
  motors.Jm: {uniform: [0.00018, 0.00022], size: 3}   # 2e-4 kg m^2 +-10 %
  motors.Bm: {uniform: [0.0009, 0.0011], size: 3}     # 1e-3 N m s/rad +-10 %
