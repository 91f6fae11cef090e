"""``wbc compare``: push-recovery campaigns of the distribution strategies, their capture regions
against the ideal LIP's (:mod:`~wbc.campaign.lip_limit`), run on a process pool or Dask.

Modules: :mod:`~wbc.campaign.lip_limit` (the physical limit), :mod:`~wbc.campaign.spec` (one
run's configuration and its hash), :mod:`~wbc.campaign.perturb` (robustness axes applied to a
prepared run), :mod:`~wbc.campaign.run` (one run and its metrics), :mod:`~wbc.campaign.bisection`
(the search of the largest survived impulse), :mod:`~wbc.campaign.store` (results appended,
resumed), :mod:`~wbc.campaign.engine` (executors, progress), :mod:`~wbc.campaign.compare` (a
whole campaign, its summary table), :mod:`~wbc.campaign.report` (plots, table, CSV),
:mod:`~wbc.campaign.cli_compare` (the ``wbc compare`` command).
"""
