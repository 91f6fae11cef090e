"""QP building blocks: variable layout, objective and constraint records, assembly, solving."""

from wbc.qp.layout import VariableLayout
from wbc.qp.records import Equality, Inequality, Objective

__all__ = ["Equality", "Inequality", "Objective", "VariableLayout"]
