"""Studies made of many runs: compare controllers, sweeps and Monte Carlo, gain tuning.

Import the entry points from their modules (:mod:`.compare`, :mod:`.sweep`, :mod:`.tune`);
the top-level package re-exports them.
"""
