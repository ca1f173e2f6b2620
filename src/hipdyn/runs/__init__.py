"""The runs layer: one function per job of the workflow, each taking the configuration and a
name and returning what the job writes.

* :mod:`.case` -- :func:`~.case.run_case` (``hipdyn run``) and :func:`~.case.to_dataset`,
  a trajectory's dataset with its peaks, spectra and physics checks;
* :mod:`.study` -- :func:`~.study.run_chunk` (``hipdyn chunk``: the points of one chunk of a
  parameter, variants or ensemble study);
* :mod:`.spatial` -- :func:`~.spatial.run_spatial_case` (``hipdyn spatial-case``),
  :func:`~.spatial.run_wear` (``hipdyn wear``) and :func:`~.spatial.run_wear_study_chunk`
  (``hipdyn wear-study-chunk``);
* :mod:`.gather` -- :func:`~.gather.study_dataset` (``hipdyn study``) and
  :func:`~.gather.wear_study_dataset` (``hipdyn wear-study``), from the summaries;
* :mod:`.tables` -- Tables 1 and 2 (``hipdyn table1``, ``hipdyn table2``);
* :mod:`.wear_compare` -- :func:`~.wear_compare.simulator_runs` (``hipdyn wear-compare``: the
  runs of one hip simulator) and :func:`~.wear_compare.wear_compare_table` (``hipdyn
  wear-compare-table``: the comparison table from the runs of them all);
* :mod:`.worn_cup` -- :func:`~.worn_cup.run_worn_cup` (``hipdyn worn-cup``: a cup that wears,
  an entry of the configuration's ``worn_cup`` section).

The runs layer sits above :mod:`hipdyn.engines` and :mod:`hipdyn.analysis`, which compute,
and :mod:`hipdyn.io`, which only lays out and writes files; the command line calls it.  This
package file imports none of its modules, so that a job's code (:func:`hipdyn.sources.code_of`)
is the module it runs and what that imports.
"""
