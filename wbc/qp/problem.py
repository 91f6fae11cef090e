"""The QP in standard form, and the assembler that fills it in place from the records each tick.

.. math::

    \\min_x \\; \\tfrac12 x^T H x + g^T x \\quad \\text{s.t.} \\quad
    A x = b, \\quad l \\le C x \\le u, \\quad lb \\le x \\le ub

:class:`QpProblem` owns one set of arrays, sized once. :class:`QpAssembler` sizes it from the row
counts of the :class:`~wbc.qp.records.Objective`, :class:`~wbc.qp.records.Equality` and
:class:`~wbc.qp.records.Inequality` records it is given (fixed forever: a record that does not
apply this tick is relaxed, not removed) and :meth:`QpAssembler.assemble` refills it from the
records' current arrays without allocating anything large:

.. math::

    H = \\sum_k A_k^T W_k A_k + \\varepsilon I, \\qquad g = -\\sum_k A_k^T W_k b_k,
    \\qquad W_k = \\mathrm{diag}(w_k)

computed as a single product of the stacked, row-scaled objective matrix
:math:`\\bar A = [\\sqrt{W_k} A_k]_k` with itself, :math:`H = \\bar A^T \\bar A`.
Priorities are ignored here (a weighted QP); see :mod:`wbc.qp.hierarchy` for strict ones.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wbc.exceptions import WbcError
from wbc.qp.layout import VariableLayout
from wbc.qp.records import Equality, Inequality, Objective

__all__ = ["QpAssembler", "QpProblem", "Residuals"]


def _unique_names(names: Sequence[str]) -> list[str]:
    """Names made unique by suffixing repeats with ``[k]`` (diagnostic keys)."""
    seen: dict[str, int] = {}
    out = []
    for name in names:
        k = seen.get(name, 0)
        seen[name] = k + 1
        out.append(name if k == 0 else f"{name}[{k}]")
    return out


def _row_ranges(rows: Sequence[int]) -> list[slice]:
    """Consecutive slices of the given lengths."""
    out, start = [], 0
    for m in rows:
        out.append(slice(start, start + m))
        start += m
    return out


@dataclass(eq=False)
class QpProblem:
    """A dense QP in standard form; every array is allocated once and filled in place.

    Attributes:
        H: Hessian (n, n), symmetric positive semi-definite.
        g: linear term (n,).
        A: equality matrix (me, n).
        b: equality right-hand side (me,).
        C: inequality matrix (mi, n).
        l: inequality lower bound (mi,), ``-inf`` for a free side.
        u: inequality upper bound (mi,), ``+inf`` for a free side.
        lb: variable lower bound (n,), ``-inf`` where free.
        ub: variable upper bound (n,), ``+inf`` where free.
    """

    H: np.ndarray
    g: np.ndarray
    A: np.ndarray
    b: np.ndarray
    C: np.ndarray
    l: np.ndarray  # noqa: E741 — the usual name of the lower bound
    u: np.ndarray
    lb: np.ndarray
    ub: np.ndarray

    @classmethod
    def zeros(cls, n: int, n_eq: int = 0, n_ineq: int = 0) -> QpProblem:
        """A problem of n variables, ``n_eq`` equality and ``n_ineq`` inequality rows.

        Everything is zero, inequality rows and bounds are free (:math:`\\pm\\infty`).
        """
        if n <= 0 or n_eq < 0 or n_ineq < 0:
            raise WbcError(f"invalid QP size n={n}, n_eq={n_eq}, n_ineq={n_ineq}")
        return cls(
            H=np.zeros((n, n)),
            g=np.zeros(n),
            A=np.zeros((n_eq, n)),
            b=np.zeros(n_eq),
            C=np.zeros((n_ineq, n)),
            l=np.full(n_ineq, -np.inf),
            u=np.full(n_ineq, np.inf),
            lb=np.full(n, -np.inf),
            ub=np.full(n, np.inf),
        )

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.g.shape[0]

    @property
    def n_eq(self) -> int:
        """Number of equality rows."""
        return self.A.shape[0]

    @property
    def n_ineq(self) -> int:
        """Number of (two-sided) inequality rows."""
        return self.C.shape[0]

    def objective(self, x: np.ndarray) -> float:
        """:math:`\\tfrac12 x^T H x + g^T x`."""
        return float(0.5 * (x @ self.H @ x) + self.g @ x)

    # The violations use ndarray methods: np.max & co. cost 3-5 µs a call in wrappers alone.

    def equality_violation(self, x: np.ndarray) -> float:
        """Largest :math:`|A x - b|` (0 without equality rows)."""
        return float(np.abs(self.A @ x - self.b).max(initial=0.0))

    def inequality_violation(self, x: np.ndarray) -> float:
        """Largest amount by which :math:`l \\le C x \\le u` is broken (0 when feasible)."""
        y = self.C @ x
        return float(np.maximum(self.l - y, y - self.u).max(initial=0.0))

    def bound_violation(self, x: np.ndarray) -> float:
        """Largest amount by which :math:`lb \\le x \\le ub` is broken (0 when feasible)."""
        return float(np.maximum(self.lb - x, x - self.ub).max(initial=0.0))

    def primal_residual(self, x: np.ndarray) -> float:
        """Largest equality, inequality or bound violation of x."""
        return max(
            self.equality_violation(x), self.inequality_violation(x), self.bound_violation(x)
        )

    def copy(self) -> QpProblem:
        """A deep copy (own arrays), e.g. to record a tick's problem."""
        return QpProblem(
            H=self.H.copy(),
            g=self.g.copy(),
            A=self.A.copy(),
            b=self.b.copy(),
            C=self.C.copy(),
            l=self.l.copy(),
            u=self.u.copy(),
            lb=self.lb.copy(),
            ub=self.ub.copy(),
        )

    def zero_rows(self) -> tuple[np.ndarray, np.ndarray]:
        """Masks of the all-zero (relaxed) rows: equality rows (me,) and inequality rows (mi,)."""
        return ~self.A.any(axis=1), ~self.C.any(axis=1)

    def trivial_infeasibility(
        self,
        tol: float,
        zero_eq: np.ndarray | None = None,
        zero_in: np.ndarray | None = None,
    ) -> str | None:
        """Why the problem is infeasible before any solver runs, or None.

        Checks, in this order: a zero equality row with :math:`|b_i| > tol` (:math:`0 = b_i`),
        crossed inequality sides (:math:`l_i > u_i`), a zero inequality row whose sides exclude
        0 by more than ``tol``, crossed variable bounds (:math:`lb_j > ub_j`).

        Args:
            tol: accepted violation of a zero row [units of the row].
            zero_eq: :meth:`zero_rows`' equality mask, if already computed.
            zero_in: :meth:`zero_rows`' inequality mask, if already computed.

        Returns:
            A one-line reason naming the rows or variables, or None.
        """
        if zero_eq is None or zero_in is None:
            zero_eq, zero_in = self.zero_rows()
        # np.count_nonzero rather than ndarray.any: 0.5 µs instead of 1.7 µs a call here.
        if np.count_nonzero(zero_eq):
            bad = zero_eq & (np.abs(self.b) > tol)
            if np.count_nonzero(bad):
                return f"equality rows {np.flatnonzero(bad).tolist()} read 0 = b with b != 0"
        crossed = self.l > self.u
        if np.count_nonzero(crossed):
            return f"inequality rows {np.flatnonzero(crossed).tolist()} have l > u"
        if np.count_nonzero(zero_in):
            bad = zero_in & ((self.l > tol) | (self.u < -tol))
            if np.count_nonzero(bad):
                return f"inequality rows {np.flatnonzero(bad).tolist()} read l <= 0 <= u, false"
        crossed = self.lb > self.ub
        if np.count_nonzero(crossed):
            return f"variables {np.flatnonzero(crossed).tolist()} have lb > ub"
        return None

    def validate(self) -> None:
        """Raise :class:`~wbc.exceptions.WbcError` on NaN data or crossed bounds.

        Crossed bounds (:math:`l > u` or :math:`lb > ub`) make the problem trivially infeasible;
        :func:`wbc.qp.solve.solve_qp` reports them as
        :class:`~wbc.exceptions.InfeasibleProblem` before calling a solver.
        """
        for name in ("H", "g", "A", "b", "C"):
            if not np.all(np.isfinite(getattr(self, name))):
                raise WbcError(f"QP array {name} holds NaN or inf")
        for name in ("l", "u", "lb", "ub"):
            if np.any(np.isnan(getattr(self, name))):
                raise WbcError(f"QP array {name} holds NaN")


@dataclass(frozen=True)
class Residuals:
    """What a candidate x does to each record (see :meth:`QpAssembler.check`).

    Attributes:
        equalities: record name → largest :math:`|A x - b|`.
        inequalities: record name → largest violation of :math:`l \\le C x \\le u` (0 if met).
        bounds: largest violation of :math:`lb \\le x \\le ub` (0 if met).
        costs: objective name → :math:`\\tfrac12 \\sum w r^2` (not a violation; for diagnostics).
    """

    equalities: dict[str, float]
    inequalities: dict[str, float]
    bounds: float
    costs: dict[str, float]

    @property
    def max_violation(self) -> float:
        """Largest equality, inequality or bound violation."""
        return max(
            max(self.equalities.values(), default=0.0),
            max(self.inequalities.values(), default=0.0),
            self.bounds,
        )

    def worst(self) -> str:
        """A one-line description of the most violated record, e.g. ``"equality dyn: 3e-09"``."""
        items = [("bounds", self.bounds)]
        items += [(f"equality {k}", v) for k, v in self.equalities.items()]
        items += [(f"inequality {k}", v) for k, v in self.inequalities.items()]
        name, value = max(items, key=lambda kv: kv[1])
        return f"{name}: {value:.3g}"


class QpAssembler:
    """Builds one fixed-size :class:`QpProblem` from records and refills it in place each tick.

    The record lists and their row counts are fixed at construction. Each tick the callers fill
    their records' arrays (and the bounds), then :meth:`assemble` copies and combines them into
    :attr:`problem`. The record arrays may be replaced by new arrays of the same shape between
    ticks: they are read afresh at every :meth:`assemble`.

    Bounds: :attr:`lb` and :attr:`ub` (n,) belong to the assembler (``±inf`` by default, or the
    arrays passed in, kept by reference); callers write into them, e.g.
    ``asm.set_bounds("tau", -tau_max, tau_max)``, and :meth:`assemble` copies them into the
    problem. (Equal bounds lb = ub are accepted but made quadprog fail on the whole-body QP.)

    Args:
        layout: the decision vector's layout (or its size n).
        objectives: weighted residuals summed into H and g.
        equalities: stacked, in order, into A, b.
        inequalities: stacked, in order, into C, l, u.
        lb: variable lower bound (n,) kept by reference, or None for ``-inf``.
        ub: variable upper bound (n,) kept by reference, or None for ``+inf``.
        regularization: ε added to the diagonal of H [cost units / x²], ≥ 0; a small value
            (1e-9 … 1e-6) makes H positive definite, which quadprog requires.

    Raises:
        WbcError: on a record whose arrays do not match n or its own row count.
    """

    def __init__(
        self,
        layout: VariableLayout | int,
        objectives: Sequence[Objective] = (),
        equalities: Sequence[Equality] = (),
        inequalities: Sequence[Inequality] = (),
        lb: np.ndarray | None = None,
        ub: np.ndarray | None = None,
        regularization: float = 0.0,
    ) -> None:
        n = layout.size if isinstance(layout, VariableLayout) else int(layout)
        self.layout = layout if isinstance(layout, VariableLayout) else None
        self.objectives = tuple(objectives)
        self.equalities = tuple(equalities)
        self.inequalities = tuple(inequalities)
        if regularization < 0.0 or not np.isfinite(regularization):
            raise WbcError(f"regularization must be finite and >= 0, got {regularization}")
        self.regularization = float(regularization)
        for obj in self.objectives:
            _check_shapes("objective", obj.name, n, obj.A, obj.b, obj.weight)
        for eq in self.equalities:
            _check_shapes("equality", eq.name, n, eq.A, eq.b)
        for ineq in self.inequalities:
            _check_shapes("inequality", ineq.name, n, ineq.C, ineq.l, ineq.u)

        self.lb = _bound_array(lb, n, -np.inf, "lb")
        self.ub = _bound_array(ub, n, np.inf, "ub")

        self._obj_rows = _row_ranges([o.rows for o in self.objectives])
        self._eq_rows = _row_ranges([e.rows for e in self.equalities])
        self._ineq_rows = _row_ranges([i.rows for i in self.inequalities])
        self._obj_names = _unique_names([o.name for o in self.objectives])
        self._eq_names = _unique_names([e.name for e in self.equalities])
        self._ineq_names = _unique_names([i.name for i in self.inequalities])
        n_obj = sum(o.rows for o in self.objectives)
        self.problem = QpProblem.zeros(
            n, sum(e.rows for e in self.equalities), sum(i.rows for i in self.inequalities)
        )
        # Stacked, row-scaled objective: A_bar = sqrt(W) A, b_bar = sqrt(W) b.
        self._A_bar = np.zeros((n_obj, n))  # (n_obj, n)
        self._b_bar = np.zeros(n_obj)
        self._sqrt_w = np.zeros(n_obj)
        self._diag = np.einsum("ii->i", self.problem.H)  # writable view of diag(H)

    @property
    def n(self) -> int:
        """Number of variables."""
        return self.problem.n

    def set_bounds(self, block: str, lower: float | np.ndarray, upper: float | np.ndarray) -> None:
        """Set :math:`lower \\le x_{block} \\le upper` on a layout block (takes effect at assemble).

        Args:
            block: a block name of the layout ("tau", "w1", ...).
            lower: scalar or array of the block's size; ``-inf`` for free.
            upper: scalar or array of the block's size; ``+inf`` for free.
        """
        s = self._block(block)
        self.lb[s] = lower
        self.ub[s] = upper

    def relax_bounds(self, block: str | None = None) -> None:
        """Free the bounds of one layout block, or of every variable when ``block`` is None."""
        s = slice(None) if block is None else self._block(block)
        self.lb[s] = -np.inf
        self.ub[s] = np.inf

    def _block(self, block: str) -> slice:
        if self.layout is None:
            raise WbcError("block names need an assembler built from a VariableLayout")
        return self.layout.slice(block)

    def assemble(self) -> QpProblem:
        """Refill :attr:`problem` in place from the records' current arrays and the bounds.

        .. math::

            H = \\bar A^T \\bar A + \\varepsilon I, \\quad g = -\\bar A^T \\bar b, \\quad
            \\bar A = [\\sqrt{W_k} A_k]_k, \\quad \\bar b = [\\sqrt{W_k} b_k]_k

        Returns:
            :attr:`problem` (the same object every tick).

        Raises:
            WbcError: if an objective has a negative weight.
        """
        p = self.problem
        A_bar, b_bar, sqrt_w = self._A_bar, self._b_bar, self._sqrt_w
        for obj, rows in zip(self.objectives, self._obj_rows, strict=True):
            sqrt_w[rows] = obj.weight
            b_bar[rows] = obj.b
            A_bar[rows] = obj.A
        if sqrt_w.size:
            if sqrt_w.min() < 0.0:
                self._raise_negative_weight()
            np.sqrt(sqrt_w, out=sqrt_w)
            np.multiply(A_bar, sqrt_w[:, None], out=A_bar)
            np.multiply(b_bar, sqrt_w, out=b_bar)
            np.dot(A_bar.T, A_bar, out=p.H)
            np.dot(A_bar.T, b_bar, out=p.g)
            np.negative(p.g, out=p.g)
        else:
            p.H.fill(0.0)
            p.g.fill(0.0)
        if self.regularization:
            self._diag += self.regularization
        for eq, rows in zip(self.equalities, self._eq_rows, strict=True):
            p.A[rows] = eq.A
            p.b[rows] = eq.b
        for ineq, rows in zip(self.inequalities, self._ineq_rows, strict=True):
            p.C[rows] = ineq.C
            p.l[rows] = ineq.l
            p.u[rows] = ineq.u
        p.lb[:] = self.lb
        p.ub[:] = self.ub
        return p

    def _raise_negative_weight(self) -> None:
        for name, obj in zip(self._obj_names, self.objectives, strict=True):
            if np.any(obj.weight < 0.0):
                raise WbcError(
                    f"objective {name!r} has a negative weight {float(np.min(obj.weight))}; "
                    "weights must be >= 0"
                )

    def check(self, x: np.ndarray) -> Residuals:
        """Residuals of x against every record of the last :meth:`assemble`.

        Reads the assembled :attr:`problem` (what the solver saw), not the records' arrays,
        which may already have been refilled for the next tick. Objective costs are
        :math:`\\tfrac12 \\sum_i w_i (A x - b)_i^2` from the stacked, scaled rows.

        Args:
            x: candidate (n,).
        """
        p = self.problem
        abs_eq = np.abs(p.A @ x - p.b)
        y_in = p.C @ x
        over = np.maximum(p.l - y_in, y_in - p.u)
        r_obj = self._A_bar @ x - self._b_bar
        return Residuals(
            equalities={
                name: float(abs_eq[rows].max(initial=0.0))
                for name, rows in zip(self._eq_names, self._eq_rows, strict=True)
            },
            inequalities={
                name: float(over[rows].max(initial=0.0))
                for name, rows in zip(self._ineq_names, self._ineq_rows, strict=True)
            },
            bounds=p.bound_violation(x),
            costs={
                name: 0.5 * float(r_obj[rows] @ r_obj[rows])
                for name, rows in zip(self._obj_names, self._obj_rows, strict=True)
            },
        )


def _check_shapes(kind: str, name: str, n: int, M: np.ndarray, *vectors: np.ndarray) -> None:
    """Raise WbcError unless M is (m, n) and every vector is (m,)."""
    if M.ndim != 2 or M.shape[1] != n:
        raise WbcError(f"{kind} {name!r}: matrix has shape {M.shape}, expected (m, {n})")
    for v in vectors:
        if v.shape != (M.shape[0],):
            raise WbcError(f"{kind} {name!r}: vector has shape {v.shape}, expected ({M.shape[0]},)")


def _bound_array(bound: np.ndarray | None, n: int, fill: float, name: str) -> np.ndarray:
    if bound is None:
        return np.full(n, fill)
    if bound.shape != (n,):
        raise WbcError(f"{name} has shape {bound.shape}, expected ({n},)")
    return bound
