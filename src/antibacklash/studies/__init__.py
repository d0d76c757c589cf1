"""Studies: many simulations and what they show (docs/design.md, section 10).

* :mod:`.paper`: the paper's experiment (every controller without and with antibacklash) and its
  claims, measured (:func:`~.paper.experiment` -> :class:`~.paper.Experiment`);
* :mod:`.backlash_study`: the same controllers on the gear-backlash plant, over the play
  (:func:`~.backlash_study.backlash_study` -> :class:`~.backlash_study.BacklashStudy`);
* :mod:`.methods`: the distribution methods side by side on that plant
  (:func:`~.methods.method_comparison` -> :class:`~.methods.MethodComparison`);
* :mod:`.plan`: the fastest backlash-free law (:func:`~.plan.plan`, :func:`~.plan.plan_outputs`
  -> :class:`~.plan.PlanStudy`);
* :mod:`.sweep`: parameter sweeps on Dask, with an atomic ``results.csv`` and ``--resume``
  (:func:`~.sweep.run_sweep` -> :class:`~.sweep.SweepOutcome`);
* :mod:`.backlash_free`: the backlash-free workspace at a required acceleration, the margin
  of its box on a grid (:func:`~.backlash_free.backlash_free_workspace` ->
  :class:`~.backlash_free.WorkspaceStudy`, ``antibacklash workspace``);
* :mod:`.design`: robot geometries for a larger backlash-free workspace, by differential
  evolution (:func:`~.design.design_study` -> :class:`~.design.DesignStudy`);
* :mod:`.workspace` and :mod:`.single_run`: what ``robot show`` and ``animate`` show.

Studies compute and record: each returns its result (runs, summary document, checks or claims,
``interrupted``, :class:`~.stopping.StudyResult`), and every number a summary, check or figure
holds is computed here or below. :mod:`antibacklash.reporting` writes what a person reads.
"""
