"""``wbc bench``: the controller's own QPs as a solver benchmark, in qpbenchmark's format.

Stages, each a small typed record: recordings (:mod:`wbc.qp.recording`) → :class:`BenchProblem`
(:mod:`wbc.bench.problems`) → one :class:`BenchResult` per (problem, solver, settings, start)
(:mod:`wbc.bench.engine`, judged by :mod:`wbc.bench.checks`) → summaries
(:mod:`wbc.bench.summary`) → report, CSV, plots (:mod:`wbc.bench.report`) and a qpbenchmark test
set (:mod:`wbc.bench.export`). The default test set comes from the shipped presets
(:mod:`wbc.bench.default_set`); the command is :mod:`wbc.bench.command`. The report, the
settings and the exported test set use the optional ``qpbenchmark`` package (``wbc[solvers]``);
the engine and the checks need only qpsolvers.
"""
