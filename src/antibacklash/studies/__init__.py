"""Studies: many simulations and what they show (docs/design.md, section 10).

* :mod:`.paper`: the paper's experiment (every controller without and with antibacklash) and its
  claims, measured;
* :mod:`.backlash`: the same controllers on the gear-backlash plant, over the play;
* :mod:`.sweep`: parameter sweeps on Dask, with an atomic ``results.csv`` and ``--resume``.

Studies compute and record; :mod:`antibacklash.reporting` draws and writes what a person reads.
"""
