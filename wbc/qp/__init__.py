"""QP building blocks: variable layout, objective and constraint records, assembly, solving
(one-off with :func:`solve_qp`, per tick with a persistent :func:`make_backend`)."""

from wbc.qp.backends import QpBackend, make_backend
from wbc.qp.hierarchy import HierarchySolution, solve_assembler_hierarchy, solve_hierarchy
from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler, QpProblem, Residuals
from wbc.qp.records import Equality, Inequality, Objective
from wbc.qp.solve import Solution, solve_qp

__all__ = [
    "Equality",
    "HierarchySolution",
    "Inequality",
    "Objective",
    "QpAssembler",
    "QpBackend",
    "QpProblem",
    "Residuals",
    "Solution",
    "VariableLayout",
    "make_backend",
    "solve_assembler_hierarchy",
    "solve_hierarchy",
    "solve_qp",
]
