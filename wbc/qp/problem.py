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

Per tick, the cost is a few NumPy calls whatever the number of records: the records' arrays
are views of the assembler's stacks (the records are filled in place, the stacks need no
copying), and the problem's own checks run on its rows in one stack.
:class:`Elimination` gives the same QP with the variables that equality rows define
(:math:`A_{R,E} = -I`, e.g. τ through the actuated rows of the dynamics) eliminated.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from wbc.exceptions import WbcError
from wbc.qp.layout import VariableLayout
from wbc.qp.records import Equality, Inequality, Objective, array_replacements

__all__ = ["Elimination", "QpAssembler", "QpProblem", "Residuals", "index_run"]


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


#: The fields of a :meth:`QpProblem.zeros` problem (all but H and g are views of its row
#: stack): reassigning any of them drops the stack (its shapes are no longer known either).
_STACKED_FIELDS = frozenset({"H", "g", "A", "b", "C", "l", "u", "lb", "ub"})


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

    A problem made by :meth:`zeros` keeps its rows in one stack, :math:`K = [I; C; A]` with
    the sides :math:`[lb; l; b]` and :math:`[ub; u; b]` (A, C, b, l, u, lb, ub are views of
    them), so that the checks a solver backend runs every tick (:meth:`primal_residual`,
    :meth:`screen`) take one NumPy call where they would take three; a problem built from
    separate arrays gives the same answers. The order is DAQP's (the simple bounds first, then
    the general rows): its backend (:class:`~wbc.qp.backends.DaqpBackend`) reads the rows and
    sides where they are.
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

    def __post_init__(self) -> None:
        self._stack: _Stack | None = None

    def __setattr__(self, name: str, value: object) -> None:
        object.__setattr__(self, name, value)
        if name in _STACKED_FIELDS:  # a field replaced: no longer a view of the stack
            object.__setattr__(self, "_stack", None)

    @classmethod
    def zeros(cls, n: int, n_eq: int = 0, n_ineq: int = 0) -> QpProblem:
        """A problem of n variables, ``n_eq`` equality and ``n_ineq`` inequality rows.

        Everything is zero, inequality rows and bounds are free (:math:`\\pm\\infty`).
        """
        if n <= 0 or n_eq < 0 or n_ineq < 0:
            raise WbcError(f"invalid QP size n={n}, n_eq={n_eq}, n_ineq={n_ineq}")
        k = n + n_ineq  # the simple bounds and the inequality rows
        K = np.zeros((k + n_eq, n))  # (n + mi + me, n): [I; C; A]
        K[:n] = np.eye(n)
        lower = np.full(k + n_eq, -np.inf)  # [lb; l; b]
        upper = np.full(k + n_eq, np.inf)  # [ub; u; b]
        lower[k:] = upper[k:] = 0.0
        problem = cls(
            H=np.zeros((n, n)),
            g=np.zeros(n),
            A=K[k:],
            b=lower[k:],
            C=K[n:k],
            l=lower[n:k],
            u=upper[n:k],
            lb=lower[:n],
            ub=upper[:n],
        )
        problem._stack = _Stack(K, lower, upper, problem)
        return problem

    def _stacked(self) -> _Stack | None:
        """The row stack of a :meth:`zeros` problem, None once a field was reassigned (while it
        is there, every field is the array :meth:`zeros` made, of the same shape)."""
        return self._stack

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
        stack = self._stacked()
        if stack is None:
            return max(
                self.equality_violation(x), self.inequality_violation(x), self.bound_violation(x)
            )
        # [x; Cx; Ax] against [lb; l; b] and [ub; u; b]: |Ax - b| = max(b - Ax, Ax - b)
        y = stack.K.dot(x, out=stack.y)
        upper = stack.upper
        np.copyto(stack.upper_b, self.b)
        below = np.subtract(stack.lower, y, out=stack.below)
        np.maximum(below, np.subtract(y, upper, out=stack.above), out=below)
        return max(float(below.max()), 0.0)  # NaN stays NaN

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
        stack = self._stacked()
        if stack is None:
            return ~self.A.any(axis=1), ~self.C.any(axis=1)
        mi = self.l.shape[0]
        zero = ~stack.rows.any(axis=1)  # [C; A]
        return zero[mi:], zero[:mi]

    def screen(self, tol: float) -> tuple[np.ndarray | None, np.ndarray | None, str | None]:
        """:meth:`zero_rows` and :meth:`trivial_infeasibility` together, as a backend needs them
        before each solve.

        Args:
            tol: accepted violation of a zero row [units of the row].

        Returns:
            ``(zero_eq, zero_in, reason)``: the masks of :meth:`zero_rows`, both None when no
            row is all-zero (the common case, found for a :meth:`zeros` problem with one
            product of its rows' absolute values and one count), and
            :meth:`trivial_infeasibility`'s reason or None.
        """
        stack = self._stacked()
        if stack is None:
            zero_eq, zero_in = self.zero_rows()
        else:
            # a row is zero iff the sum of its |entries| is (no cancellation; NaN is nonzero)
            sums = np.abs(stack.rows, out=stack.abs_rows).dot(stack.ones, out=stack.sums)
            flags, k = stack.flags, sums.shape[0]  # [zero rows C, A; crossed lb > ub, l > u]
            np.equal(sums, 0.0, out=flags[:k])
            np.greater(stack.lower_lu, stack.upper_lu, out=flags[k:])
            if not np.count_nonzero(flags):
                return None, None, None
            mi = self.l.shape[0]
            zero_eq, zero_in = flags[mi:k].copy(), flags[:mi].copy()
        reason = self.trivial_infeasibility(tol, zero_eq, zero_in)
        if not (np.count_nonzero(zero_eq) or np.count_nonzero(zero_in)):
            return None, None, reason
        return zero_eq, zero_in, reason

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
        stack = self._stacked()
        if (  # one test each for the crossed sides and the zero rows
            stack is not None
            and not np.count_nonzero(stack.lower_lu > stack.upper_lu)
            and not (np.count_nonzero(zero_eq) + np.count_nonzero(zero_in))
        ):
            return None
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


class _Stack:
    """A :meth:`QpProblem.zeros` problem's rows and sides in one array each, with the work arrays
    of its checks."""

    def __init__(
        self, K: np.ndarray, lower: np.ndarray, upper: np.ndarray, problem: QpProblem
    ) -> None:
        self.K, self.lower, self.upper = K, lower, upper  # [I; C; A], [lb; l; b], [ub; u; b]
        p = problem
        n, k = p.g.shape[0], p.g.shape[0] + p.C.shape[0]
        self.rows = K[n:]  # [C; A]
        self.lower_lu, self.upper_lu = lower[:k], upper[:k]  # the sides that can cross
        self.upper_b = upper[k:]  # b's copy in upper (b itself is the view of lower)
        # work arrays of the checks, so that a tick's checks allocate nothing
        m = K.shape[0]
        self.y = np.empty(m)  # K x
        self.below = np.empty(m)  # lower - K x
        self.above = np.empty(m)  # K x - upper
        self.abs_rows = np.empty_like(self.rows)  # |[C; A]|
        self.ones = np.ones(n)
        self.sums = np.empty(m - n)  # |[C; A]| 1
        self.flags = np.empty(m - n + k, dtype=bool)  # [zero rows; crossed sides]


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

    The record lists and their row counts are fixed at construction. The assembler keeps one
    stacked array per kind of row (objective rows, equality rows, inequality rows) and **adopts**
    the records: each record's arrays (``A``, ``b``, ``weight``; ``C``, ``l``, ``u``) become
    views of its rows of those stacks, values kept, so that a record filled in place fills the
    stack and :meth:`assemble` combines a few whole arrays instead of copying every record.
    Fill the records through their attributes each tick (``obj.A[:, s] = ...``); an array taken
    from a record *before* the assembler was built is no longer the record's. A record array
    may still be replaced by a new array of the same shape between ticks: :meth:`assemble`
    notices it, copies its values into the stack and adopts it again.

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
        shared_rows: the equality and inequality records adopt views of :attr:`problem`'s own
            A, b, C, l, u (no copy at :meth:`assemble`); :meth:`check` then reads the records'
            current rows (refilled for the next tick, they are no longer what was solved).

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
        shared_rows: bool = False,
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
        n_eq = sum(e.rows for e in self.equalities)
        n_ineq = sum(i.rows for i in self.inequalities)
        self.problem = QpProblem.zeros(n, n_eq, n_ineq)
        # The stacks the records' arrays are views of (see the class docstring).
        self._A_obj = np.zeros((n_obj, n))  # (n_obj, n)
        self._b_obj = np.zeros(n_obj)
        self._w_obj = np.zeros(n_obj)
        self.shared_rows = shared_rows
        if shared_rows:
            p = self.problem
            self._A_eq, self._b_eq, self._C, self._l, self._u = p.A, p.b, p.C, p.l, p.u
        else:
            self._A_eq = np.zeros((n_eq, n))  # (n_eq, n)
            self._b_eq = np.zeros(n_eq)
            self._C = np.zeros((n_ineq, n))  # (n_ineq, n)
            self._l = np.full(n_ineq, -np.inf)
            self._u = np.full(n_ineq, np.inf)
        # Stacked, row-scaled objective: A_bar = sqrt(W) A, b_bar = sqrt(W) b.
        self._A_bar = np.zeros((n_obj, n))  # (n_obj, n)
        self._A_bar_T = self._A_bar.T  # the view whose .dot gives H = A_bar^T A_bar (syrk)
        self._b_bar = np.zeros(n_obj)
        self._sqrt_w = np.zeros(n_obj)
        self._negative = np.zeros(n_obj, dtype=bool)  # the weights' check
        self._sqrt_from: bytes | None = None  # the stacked weights sqrt_w was taken from
        self._sqrt_w_col = self._sqrt_w[:, None]  # (n_obj, 1) view
        self._diag = np.einsum("ii->i", self.problem.H)  # writable view of diag(H)
        self._obj_views: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        self._eq_views: list[tuple[np.ndarray, np.ndarray]] = []
        self._ineq_views: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        for k in range(len(self.objectives)):
            self._obj_views.append(self._adopt_objective(k))
        for k in range(len(self.equalities)):
            self._eq_views.append(self._adopt_equality(k))
        for k in range(len(self.inequalities)):
            self._ineq_views.append(self._adopt_inequality(k))
        self._replacements_seen = array_replacements()  # every record adopted
        self._levels: tuple[tuple[int, ...], list[tuple[int, np.ndarray]]] | None = None
        self._obj_nonempty = [k for k, o in enumerate(self.objectives) if o.rows > 0]
        self._obj_starts = np.array(
            [self._obj_rows[k].start for k in self._obj_nonempty], dtype=np.intp
        )
        # weighted_objectives' flags and the stacked weights' bytes they were read from
        self._weighted: list[bool] = []
        self._weighted_from: bytes | None = None

    # --- adoption ---------------------------------------------------------------------------

    def _adopt_objective(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        obj, rows = self.objectives[k], self._obj_rows[k]
        _check_shapes("objective", obj.name, self.n, obj.A, obj.b, obj.weight)
        A, b, w = self._A_obj[rows], self._b_obj[rows], self._w_obj[rows]
        A[...], b[...], w[...] = obj.A, obj.b, obj.weight
        obj.A, obj.b, obj.weight = A, b, w
        return A, b, w

    def _adopt_equality(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        eq, rows = self.equalities[k], self._eq_rows[k]
        _check_shapes("equality", eq.name, self.n, eq.A, eq.b)
        A, b = self._A_eq[rows], self._b_eq[rows]
        A[...], b[...] = eq.A, eq.b
        eq.A, eq.b = A, b
        return A, b

    def _adopt_inequality(self, k: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ineq, rows = self.inequalities[k], self._ineq_rows[k]
        _check_shapes("inequality", ineq.name, self.n, ineq.C, ineq.l, ineq.u)
        C, l, u = self._C[rows], self._l[rows], self._u[rows]  # noqa: E741
        C[...], l[...], u[...] = ineq.C, ineq.l, ineq.u
        ineq.C, ineq.l, ineq.u = C, l, u
        return C, l, u

    def _readopt(self) -> None:
        """Adopt again every record array replaced since the last call: one comparison when no
        record array was assigned anywhere since (:func:`~wbc.qp.records.array_replacements`),
        else a look at each record."""
        if array_replacements() == self._replacements_seen:
            return
        views = self._obj_views
        for k, obj in enumerate(self.objectives):
            A, b, w = views[k]
            if obj.A is not A or obj.b is not b or obj.weight is not w:
                views[k] = self._adopt_objective(k)
        eq_views = self._eq_views
        for k, eq in enumerate(self.equalities):
            A, b = eq_views[k]
            if eq.A is not A or eq.b is not b:
                eq_views[k] = self._adopt_equality(k)
        ineq_views = self._ineq_views
        for k, ineq in enumerate(self.inequalities):
            C, l, u = ineq_views[k]  # noqa: E741
            if ineq.C is not C or ineq.l is not l or ineq.u is not u:
                ineq_views[k] = self._adopt_inequality(k)
        self._replacements_seen = array_replacements()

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

    # --- each tick --------------------------------------------------------------------------

    def refresh(self, *, constraints: bool = True) -> None:
        """Read the records: adopt replaced arrays, scale the objective rows, copy the
        constraint rows and bounds into :attr:`problem` (all of :meth:`assemble` but H and g).

        Afterwards :attr:`stacked_objective` holds :math:`(\\bar A, \\bar b)`. The weights'
        check and square roots are redone only when the stacked weights changed (bytewise).

        Args:
            constraints: also copy the equality and inequality rows and the bounds into
                :attr:`problem` (False: only the stacks are current, e.g. when the problem
                solved is a reduced one built from them).

        Raises:
            WbcError: if an objective has a negative weight.
        """
        self._readopt()
        sqrt_w = self._sqrt_w
        if sqrt_w.size:
            weights = self._w_obj.tobytes()
            if weights != self._sqrt_from:  # the weights changed: checked, and their roots
                if np.count_nonzero(np.less(self._w_obj, 0.0, out=self._negative)):
                    self._raise_negative_weight()
                np.sqrt(self._w_obj, out=sqrt_w)
                self._sqrt_from = weights
            np.multiply(self._A_obj, self._sqrt_w_col, out=self._A_bar)
            np.multiply(self._b_obj, sqrt_w, out=self._b_bar)
        if constraints:
            p = self.problem
            if not self.shared_rows:
                np.copyto(p.A, self._A_eq)
                np.copyto(p.b, self._b_eq)
                np.copyto(p.C, self._C)
                np.copyto(p.l, self._l)
                np.copyto(p.u, self._u)
            np.copyto(p.lb, self.lb)
            np.copyto(p.ub, self.ub)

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
        self.refresh()
        p = self.problem
        if self._sqrt_w.size:
            self._A_bar_T.dot(self._A_bar, out=p.H)
            self._A_bar_T.dot(self._b_bar, out=p.g)
            np.negative(p.g, out=p.g)
        else:
            p.H.fill(0.0)
            p.g.fill(0.0)
        if self.regularization:
            self._diag += self.regularization
        return p

    def weighted_objectives(self) -> list[bool]:
        """Per objective, whether any of its rows has a weight > 0 (an objective whose weights
        are all 0 adds nothing to H and g; one reduction over the stacked weights, redone only
        when the stacked weights differ from the last call's, compared bytewise; the list is
        the assembler's: do not modify)."""
        self._readopt()
        weights = self._w_obj.tobytes()
        if weights != self._weighted_from:
            flags = [False] * len(self.objectives)
            if self._w_obj.size:
                peaks = (np.maximum.reduceat(self._w_obj, self._obj_starts) > 0.0).tolist()
                for k, flag in zip(self._obj_nonempty, peaks, strict=True):
                    flags[k] = flag
            self._weighted, self._weighted_from = flags, weights
        return self._weighted

    @property
    def stacked_objective(self) -> tuple[np.ndarray, np.ndarray]:
        """:math:`(\\bar A, \\bar b)` (n_obj, n), (n_obj,) of the last :meth:`refresh` or
        :meth:`assemble` (the assembler's arrays: do not modify)."""
        return self._A_bar, self._b_bar

    @property
    def stacked_constraints(self) -> tuple[np.ndarray, ...]:
        """The records' stacks (A, b, C, l, u) as the records hold them now (do not modify)."""
        return self._A_eq, self._b_eq, self._C, self._l, self._u

    def priority_levels(self) -> list[tuple[int, np.ndarray]]:
        """Rows of :attr:`stacked_objective` per priority level: (priority, row indices),
        most important (lowest) first; read from the objectives' current ``priority``."""
        key = tuple(o.priority for o in self.objectives)
        if self._levels is None or self._levels[0] != key:
            rows: dict[int, list[int]] = {}
            for priority, span in zip(key, self._obj_rows, strict=True):
                rows.setdefault(priority, []).extend(range(span.start, span.stop))
            levels = [(k, np.array(rows[k], dtype=np.intp)) for k in sorted(rows)]
            self._levels = (key, levels)
        return self._levels[1]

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


class Elimination:
    """The assembler's QP with variables eliminated through the equality rows that define them.

    Equality rows R whose columns E read :math:`-I` (:math:`A_{R,E} = -I`, e.g. the actuated
    rows of the floating-base dynamics, :math:`M_a \\dot v - \\tau - J_a^T w = b_a`) give
    :math:`x_E = A_{R,K}\\, x_K - b_R` with K the other columns. With :math:`z = x_K`,

    .. math::

        x = T z + t, \\qquad T = \\begin{bmatrix} I \\\\ A_{R,K} \\end{bmatrix}, \\qquad
        t = \\begin{bmatrix} 0 \\\\ -b_R \\end{bmatrix}
        \\quad \\text{(rows K, then E, in x's order)}

    and the QP in z is, with :math:`\\bar A, \\bar b` the stacked, scaled objective and O the
    other equality rows,

    .. math::

        H_z = (\\bar A T)^T \\bar A T + \\varepsilon T^T T, \\quad
        g_z = -(\\bar A T)^T (\\bar b - \\bar A t) + \\varepsilon T^T t, \\quad
        A_O T z = b_O - A_O t, \\quad
        \\begin{bmatrix} l - C t \\\\ lb_E - t_E \\end{bmatrix} \\le
        \\begin{bmatrix} C T \\\\ A_{R,K} \\end{bmatrix} z \\le
        \\begin{bmatrix} u - C t \\\\ ub_E - t_E \\end{bmatrix}, \\quad
        lb_K \\le z \\le ub_K

    (the bounds of the eliminated variables become inequality rows): the same QP as the
    assembler's on the set where rows R hold, which they do by construction. Sizes:
    :math:`n - |E|` variables, :math:`n_{eq} - |E|` equality rows, :math:`n_{in} + |E|`
    inequality rows. When the other rows do not involve the eliminated variables
    (:math:`A_{O,E} = 0`, :math:`C_{:,E} = 0`: ``free_rows``) they are only restricted to the
    columns K (:math:`A_O T = A_{O,K}`, :math:`A_O t = 0`), which saves four products a tick.

    Args:
        assembler: the full QP's assembler.
        columns: E, the eliminated variables (|E|,) [indices of x].
        rows: R, one equality row per eliminated variable, in the same order (|E|,) [indices
            of the stacked equality rows].
        free_rows: the caller's guarantee that no other equality row and no inequality row has
            a nonzero in the columns E (checked at the first :meth:`assemble`).

    Raises:
        WbcError: indices out of range or repeated, or (at the first :meth:`assemble`) rows R
            whose columns E are not exactly :math:`-I`, or other rows that are not free.
    """

    def __init__(
        self,
        assembler: QpAssembler,
        columns: np.ndarray,
        rows: np.ndarray,
        *,
        free_rows: bool = False,
    ) -> None:
        n, n_eq, n_in = assembler.n, assembler.problem.n_eq, assembler.problem.n_ineq
        E = np.asarray(columns, dtype=np.intp).reshape(-1)
        R = np.asarray(rows, dtype=np.intp).reshape(-1)
        m = E.size
        if (
            m == 0
            or R.size != m
            or np.unique(E).size != m
            or np.unique(R).size != m
            or E.min() < 0
            or E.max() >= n
            or R.min() < 0
            or R.max() >= n_eq
        ):
            raise WbcError(
                f"elimination: {E.size} columns in [0, {n}) and as many distinct equality rows "
                f"in [0, {n_eq}) needed, got columns {E.tolist()} and rows {R.tolist()}"
            )
        self.assembler = assembler
        self.columns, self.rows = E, R
        self.free_rows = free_rows
        keep = np.ones(n, dtype=bool)
        keep[E] = False
        K = np.flatnonzero(keep)  # (n - m,)
        self.kept = K
        other = np.ones(n_eq, dtype=bool)
        other[R] = False
        O = np.flatnonzero(other)  # noqa: E741 — (n_eq - m,)
        self.other_rows = O
        nr = n - m
        self.problem = QpProblem.zeros(nr, n_eq - m, n_in + m)
        self._E = index_run(E)
        self._R = index_run(R)
        self._T = np.zeros((n, nr))  # (n, nr)
        self._T[K, np.arange(nr)] = 1.0
        self._t = np.zeros(n)  # (n,), nonzero on E only
        # flat indices into the row-major stacks: A_{R,K}, A_{O,K}, C_{:,K}
        self._take_T = R[:, None] * n + K[None, :]
        self._take_A = O[:, None] * n + K[None, :]
        self._take_C = np.arange(n_in)[:, None] * n + K[None, :]
        self._T_E = self._T[self._E]  # a view when E is a run of indices
        self._t_E = self._t[self._E]
        self._minus_I = -np.eye(m)
        self._checked = False
        n_obj = assembler._A_obj.shape[0]
        self._AT = np.zeros((n_obj, nr))  # A_bar T
        self._AT_T = self._AT.T
        self._r_obj = np.zeros(n_obj)
        self._AeqT = np.zeros((n_eq, nr))
        self._r_eq = np.zeros(n_eq)
        self._Ct = np.zeros(n_in)

    @property
    def transform(self) -> tuple[np.ndarray, np.ndarray]:
        """(T, t) of the last :meth:`assemble`: x = T z + t (the arrays: do not modify)."""
        return self._T, self._t

    def _check(self, A_eq: np.ndarray, C: np.ndarray) -> None:
        E = self.columns
        if not np.array_equal(A_eq[self.rows][:, E], self._minus_I):
            raise WbcError(
                "elimination: the equality rows do not read -I on the eliminated columns"
            )
        if self.free_rows and (
            np.count_nonzero(A_eq[self.other_rows][:, E]) or np.count_nonzero(C[:, E])
        ):
            raise WbcError(
                "elimination: free_rows, but other equality or inequality rows involve the "
                "eliminated columns"
            )
        self._checked = True

    def assemble(self) -> QpProblem:
        """Read the assembler's records (:meth:`QpAssembler.refresh`, which leaves the full
        problem's arrays as they were) and fill :attr:`problem`, the QP in z.

        Raises:
            WbcError: at the first call, rows R that do not read -I on columns E, or rows that
                are not free (``free_rows``); a negative objective weight.
        """
        asm = self.assembler
        asm.refresh(constraints=False)
        A_bar, b_bar = asm._A_bar, asm._b_bar
        A_eq, b_eq, C, l, u = asm._A_eq, asm._b_eq, asm._C, asm._l, asm._u  # noqa: E741
        if not self._checked:
            self._check(A_eq, C)
        T, t, T_E, t_E = self._T, self._t, self._T_E, self._t_E
        np.take(A_eq, self._take_T, out=T_E)
        np.negative(b_eq[self._R], out=t_E)
        if T_E.base is not T:  # E is not a run of indices: T_E, t_E are copies
            T[self.columns] = T_E
            t[self.columns] = t_E
        p = self.problem
        # objective
        AT = self._AT
        if AT.size:
            A_bar.dot(T, out=AT)
            self._AT_T.dot(AT, out=p.H)
            r = self._r_obj
            A_bar.dot(t, out=r)
            np.subtract(b_bar, r, out=r)
            self._AT_T.dot(r, out=p.g)
            np.negative(p.g, out=p.g)
        else:
            p.H.fill(0.0)
            p.g.fill(0.0)
        eps = asm.regularization
        if eps:
            p.H += eps * (T.T @ T)
            p.g += eps * (T.T @ t)
        # the other equality rows, then the inequality rows
        mi = C.shape[0]
        if self.free_rows:
            np.take(A_eq, self._take_A, out=p.A)
            np.take(b_eq, self.other_rows, out=p.b)
            np.take(C, self._take_C, out=p.C[:mi])
            p.l[:mi] = l
            p.u[:mi] = u
        else:
            if p.n_eq:
                A_eq.dot(T, out=self._AeqT)
                np.take(self._AeqT, self.other_rows, axis=0, out=p.A)
                r_eq = self._r_eq
                A_eq.dot(t, out=r_eq)
                np.subtract(b_eq, r_eq, out=r_eq)
                np.take(r_eq, self.other_rows, out=p.b)
            if mi:
                C.dot(T, out=p.C[:mi])
                Ct = self._Ct
                C.dot(t, out=Ct)
                np.subtract(l, Ct, out=p.l[:mi])
                np.subtract(u, Ct, out=p.u[:mi])
        # the eliminated variables' bounds as rows
        p.C[mi:] = T_E
        np.subtract(asm.lb[self._E], t_E, out=p.l[mi:])
        np.subtract(asm.ub[self._E], t_E, out=p.u[mi:])
        np.take(asm.lb, self.kept, out=p.lb)
        np.take(asm.ub, self.kept, out=p.ub)
        return p

    def expand(self, z: np.ndarray) -> np.ndarray:
        """The full x = T z + t (n,) of a z (n - |E|,) (a new array)."""
        x = np.empty(self._T.shape[0])
        x[self.kept] = z
        x[self._E] = self._T_E @ z + self._t_E
        return x


def index_run(indices: np.ndarray | Sequence[int]) -> slice | np.ndarray:
    """Consecutive indices as a slice (indexing gives a view, no copy), any others as an array."""
    idx = np.asarray(indices, dtype=np.intp).reshape(-1)
    if idx.size and np.array_equal(idx, np.arange(idx[0], idx[0] + idx.size)):
        return slice(int(idx[0]), int(idx[0]) + idx.size)
    return idx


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
