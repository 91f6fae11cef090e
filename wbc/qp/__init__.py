"""QP building blocks: variable layout, objective and constraint records, assembly, solving."""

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
    "QpProblem",
    "Residuals",
    "Solution",
    "VariableLayout",
    "solve_assembler_hierarchy",
    "solve_hierarchy",
    "solve_qp",
]
