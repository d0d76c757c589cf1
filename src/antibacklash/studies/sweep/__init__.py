"""Parameter sweeps: many scenarios that differ in a few keys, run on Dask distributed.

A sweep file names a base scenario and the parameters to vary, by dotted key path into the
scenario document (``controller.antibacklash``, ``rl_margin``, ``plant.backlash.play_arcmin``,
``law.v_max``, ``plant.mismatch.mass_scale``, ``noise.seed``, ``runs[1].kp``, ...). Each run
builds its scenario with :func:`antibacklash.scenario.scenario_from_dict` (so the scenario's
validation applies to every run), checks that the path is reachable, simulates every controller
of the scenario (normally one ``[controller]`` table) and records the metrics of
:meth:`antibacklash.simulation.Result.metrics`.

Sweep file (TOML; units those of the scenario, SI)::

    scenario = "scenario.toml"      # the base scenario: a file (relative to the sweep file) ...
    # [scenario]                    # ... or an inline table with the scenario schema
    # duration = 0.5

    per_run_seed = false            # true: noise.seed of each run derived from its parameters
                                    # (default: every run uses the scenario's noise seed)

    [set]                           # optional: keys set in every run
    duration = 1.0

    [grid]                          # cartesian product of the value lists ...
    "controller.antibacklash" = ["none", "optimal"]
    rl_margin = [0.5, 1.0, 2.0]
    plant.backlash.play_arcmin = [1.0, 3.0]   # unquoted dotted keys (nested tables) work too

    [random]                        # ... and/or seeded random samples
    count = 16                      # samples (combined with every grid point)
    seed = 0
    "law.v_max" = { range = [0.2, 0.5] }            # uniform float
    "plant.mismatch.mass_scale" = { range = [0.9, 1.1], log = true }   # log-uniform
    "noise.seed" = { integers = [0, 1000] }         # uniform integer, bounds included
    "controller.type" = { choice = ["idc", "smc"] }

    [figure]                        # optional: the sweep figure (sweep.png)
    metrics = ["max_error_xy_mm", "energy_u2"]      # default
    x = "plant.backlash.play_arcmin"  # heatmap axes (default: the two numeric swept keys)
    y = "rl_margin"

A run is identified by a hash of its parameters (``run_id``), so ``--resume`` recognises the
runs already recorded even if the sweep file lists the values in another order. Runs depend only
on their parameters (seeded, deterministic), so the results are the same whatever the number of
workers; only the timing columns (``wall_s``, ``cpu_s``, ``step_time_us_median``) differ.

Output folder:

* ``results.csv``: one row per run (and per controller of the scenario): ``run_id``, ``index``
  (position in the sweep), ``scenario_run`` (the controller's index in the scenario), the
  parameters (one column per dotted key), ``status`` (``ok``, ``partial`` when the simulation
  stopped early, ``error`` when the run could not be built or simulated), ``error`` (the one-line
  message), ``wall_s`` and ``cpu_s`` (wall and CPU time of the simulation, s) and the metrics;
  per-drive lists are flattened into ``name_1`` .. ``name_n``. Every finished run is written at
  once as whole lines (appended and fsync'ed, or the file rewritten through a temporary file and
  ``os.replace``), so an interrupted sweep loses no finished run and never leaves half a row. At
  the end the rows are sorted by ``index``.
* ``sweep.json``: the sweep (base scenario, parameters, robot) and the run counts.
* ``sweep.png`` (:func:`antibacklash.reporting.write_sweep_figure`): heatmaps of the figure
  metrics over the two numeric swept keys, one panel per value of the remaining (categorical)
  keys; line or scatter plots otherwise.

Running on a cluster
--------------------
By default ``antibacklash sweep`` starts a :class:`distributed.LocalCluster` with ``--workers N``
worker processes (one thread each; default one per CPU core). To use several machines, start a
scheduler and workers and pass the scheduler's address::

    # on the scheduler machine
    dask scheduler --port 8786
    # on every worker machine (antibacklash installed, same version), one process per core
    dask worker tcp://SCHEDULER_HOST:8786 --nworkers auto --nthreads 1
    # anywhere that reaches the scheduler: the sweep file and its base scenario are read here
    antibacklash sweep study.toml --out study --scheduler tcp://SCHEDULER_HOST:8786

Only parameters travel to the workers; results come back to the client, which alone writes the
output folder. A scenario that names a robot file needs that file at the same path on the
workers (or an inline ``[robot]`` table).
"""

from ...errors import SweepError
from .results import RESULTS_NAME, ResultsFile, read_results
from .runner import SweepOutcome, run_point, run_sweep, warm_up
from .spec import Point, Sweep, load_sweep, parse_key, set_key, sweep_from_dict

__all__ = [
    "RESULTS_NAME",
    "Point",
    "ResultsFile",
    "Sweep",
    "SweepError",
    "SweepOutcome",
    "load_sweep",
    "parse_key",
    "read_results",
    "run_point",
    "run_sweep",
    "set_key",
    "sweep_from_dict",
    "warm_up",
]
