"""The three records every task and constraint hands to the assembler.

All act on the full decision vector x of a :class:`~wbc.qp.layout.VariableLayout` (n,), own
their arrays (allocated once, filled in place each tick) and keep their row count fixed:

- :class:`Objective`: a weighted least-squares term
  :math:`\\tfrac12 \\lVert \\mathrm{diag}(\\sqrt{w})(A x - b) \\rVert^2`, i.e. it adds
  :math:`A^T W A` to the Hessian and :math:`-A^T W b` to the linear term;
- :class:`Equality`: :math:`A x = b`;
- :class:`Inequality`: :math:`l \\le C x \\le u`, with :math:`\\pm\\infty` for a free side.

A row that does not apply this tick (an unloaded foot) is *relaxed*, not removed: an objective or
equality row is zeroed (0 = 0), an inequality row gets :math:`l = -\\infty, u = +\\infty`.

Every assignment of a record's array attribute (``record.A = ...``, not ``record.A[...] = ...``)
counts in :func:`array_replacements`, so that an assembler holding views of the records' arrays
notices a replaced one with one comparison instead of a look at every record.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

__all__ = ["Equality", "Inequality", "Objective", "array_replacements"]

_ARRAY_FIELDS = frozenset({"A", "b", "weight", "C", "l", "u"})


class _Record:
    """Counts the assignments of the records' array attributes (all records together)."""

    replacements = 0

    def __setattr__(self, name: str, value: object) -> None:
        object.__setattr__(self, name, value)
        if name in _ARRAY_FIELDS:
            _Record.replacements += 1


def array_replacements() -> int:
    """How many times an array attribute of a record has been assigned so far (any record,
    construction included): unchanged since a previous call means no array was replaced."""
    return _Record.replacements


@dataclass(eq=False)
class Objective(_Record):
    """Weighted residual :math:`A x - b` (m rows).

    Attributes:
        name: what it is ("com", "posture", ...), for diagnostics.
        A: (m, n).
        b: (m,).
        weight: per-row weight (m,) [-], all ≥ 0.
        priority: level in a strict hierarchy (0 = most important); ignored in a weighted QP.
    """

    name: str
    A: np.ndarray
    b: np.ndarray
    weight: np.ndarray
    priority: int = 1

    @classmethod
    def zeros(cls, name: str, rows: int, n: int, weight: float, priority: int = 1) -> Objective:
        """An all-zero objective of ``rows`` rows on n variables with a uniform weight."""
        weights = np.full(rows, float(weight))
        return cls(name, np.zeros((rows, n)), np.zeros(rows), weights, priority)

    @property
    def rows(self) -> int:
        return self.A.shape[0]

    def residual(self, x: np.ndarray) -> np.ndarray:
        """:math:`A x - b` (m,)."""
        return self.A @ x - self.b

    def cost(self, x: np.ndarray) -> float:
        """:math:`\\tfrac12 \\sum_k w_k r_k^2`."""
        r = self.residual(x)
        return 0.5 * float(np.sum(self.weight * r * r))


@dataclass(eq=False)
class Equality(_Record):
    """:math:`A x = b` (m rows)."""

    name: str
    A: np.ndarray
    b: np.ndarray

    @classmethod
    def zeros(cls, name: str, rows: int, n: int) -> Equality:
        return cls(name, np.zeros((rows, n)), np.zeros(rows))

    @property
    def rows(self) -> int:
        return self.A.shape[0]

    def violation(self, x: np.ndarray) -> float:
        """Largest :math:`|A x - b|`."""
        return float(np.max(np.abs(self.A @ x - self.b), initial=0.0))


@dataclass(eq=False)
class Inequality(_Record):
    """:math:`l \\le C x \\le u` (m rows)."""

    name: str
    C: np.ndarray
    l: np.ndarray  # noqa: E741 — the usual name of the lower bound
    u: np.ndarray = field()

    @classmethod
    def zeros(cls, name: str, rows: int, n: int) -> Inequality:
        return cls(name, np.zeros((rows, n)), np.full(rows, -np.inf), np.full(rows, np.inf))

    @property
    def rows(self) -> int:
        return self.C.shape[0]

    def relax(self) -> None:
        """Make every row free (:math:`-\\infty \\le C x \\le \\infty`)."""
        self.l[:] = -np.inf
        self.u[:] = np.inf

    def violation(self, x: np.ndarray) -> float:
        """Largest amount by which x breaks a row (0 when feasible)."""
        y = self.C @ x
        below = np.where(np.isfinite(self.l), self.l - y, 0.0)
        above = np.where(np.isfinite(self.u), y - self.u, 0.0)
        return float(max(np.max(below, initial=0.0), np.max(above, initial=0.0)))
