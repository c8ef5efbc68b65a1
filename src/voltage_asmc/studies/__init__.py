"""Studies made of many runs: compare controllers, sweeps and Monte Carlo, gain tuning.

All three run on one engine (:mod:`.engine`: a task is config data and what to
return; serially, on joblib processes or on a Dask cluster; a failing run is a
record, not the end of the study). Import the entry points from their modules
(:mod:`.compare`, :mod:`.sweep`, :mod:`.tune`); the top-level package re-exports them.
"""

#: the paper's comparison (Section V): proposed controller, eq. (32), eqs. (33)-(34);
#: here, and not in :mod:`.compare`, so that the command line's help stays light
DEFAULT_CONTROLLERS: tuple[str, ...] = ("asmc", "smc", "dsmc")
