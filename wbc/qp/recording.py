"""Recording the QPs a controller solves, in qpsolvers' form, to one compressed ``.npz`` file.

A :class:`QpRecorder` made active (``with recorder:``) receives every problem a
:class:`~wbc.qp.backends.QpBackend` solves (:func:`notify`, called by
:meth:`~wbc.qp.backends.QpBackend.solve`: the weighted QP, the wrench QP and each level of a
strict hierarchy all go through it) together with the :class:`~wbc.qp.solve.Solution` the
controller got back. Each problem is stored in qpsolvers' form

.. math::

    \\min_x \\tfrac12 x^T P x + q^T x \\quad\\text{s.t.}\\quad G x \\le h,\\; A x = b,\\;
    lb \\le x \\le ub

converted from :class:`~wbc.qp.problem.QpProblem`'s :math:`l \\le C x \\le u` by
:func:`to_qpsolvers_arrays`: a row with a finite upper side gives :math:`C_i x \\le u_i`, one with
a finite lower side :math:`-C_i x \\le -l_i` (a two-sided row gives both), a free row is
dropped, and so are the relaxed all-zero rows that hold (the backends hand those to the solver
as free rows); bounds stay ``lb``/``ub`` when all are finite, else their finite sides become
G rows: the arrays hold no infinity.

File layout (loading needs only NumPy: ``z = np.load(path)``; :func:`load_recording` does it)::

    count                 ()        number of problems K
    tick, time            (K,)      control tick [-] and its time [s]
    phase                 (K,)      one of PHASES
    case, contact_phase   (K,)      the balance case and stepping phase the phase comes from
    push_active           (K,)      a push acts on the robot at that tick
    scenario, strategy, robot, solver   (K,) str
    level                 (K,)      strict-hierarchy level, -1 for a single (weighted) QP
    stream                (K,)      index of the solver workspace (one per QP shape and level)
    found                 (K,)      the controller accepted the solution
    status                (K,) str  the solver's status
    objective             (K,)      0.5 x'Px + q'x of the controller's solution
    {k:06d}/P q G h A b lb ub       problem k; G (0, n) / A (0, n) / lb, ub (0,) when absent
    {k:06d}/x             (n,)      the solution the controller used (NaN when none)
    {k:06d}/x_prev        (n,)      the same workspace's last accepted solution before this
                                    one (NaN when none): a warm start "from the previous tick"
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from wbc.exceptions import WbcError
from wbc.qp.problem import QpProblem
from wbc.qp.solve import Solution

__all__ = [
    "PHASES",
    "PROBLEM_KEYS",
    "QpContext",
    "QpRecorder",
    "RecordedQp",
    "active_recorder",
    "load_recording",
    "notify",
    "save_recording",
    "to_qpsolvers_arrays",
]

#: Phase labels of a recorded tick, in the order a push-and-step episode visits them.
PHASES = ("quiet_stance", "push", "correction", "weight_shift", "swing", "landing")

#: The problem arrays, in qpsolvers' order.
PROBLEM_KEYS = ("P", "q", "G", "h", "A", "b", "lb", "ub")

_STR_FIELDS = ("phase", "case", "contact_phase", "scenario", "strategy", "robot", "solver")


class _Backend(Protocol):
    solver: str
    level: int


@dataclass(frozen=True)
class QpContext:
    """Where in a run a QP is solved (set by whoever drives the controller).

    Attributes:
        tick: control tick index [-] (0 at the run's start).
        time: control time [s].
        phase: one of :data:`PHASES`.
        case: the balance layer's case (``inside_sz``, ...), or "" when unknown.
        contact_phase: the stepping phase (``double_support``, ...), or "".
        push_active: a push acts on the robot during this tick.
    """

    tick: int
    time: float
    phase: str
    case: str = ""
    contact_phase: str = ""
    push_active: bool = False


@dataclass(frozen=True)
class RecordedQp:
    """One recorded QP in qpsolvers' form, the controller's solution and its context.

    Attributes:
        arrays: ``P`` (n, n), ``q`` (n,), ``G`` (m_in, n), ``h`` (m_in,), ``A`` (m_eq, n),
            ``b`` (m_eq,), ``lb``, ``ub`` (n,) or (0,) when absent.
        x: the solution the controller used (n,), NaN when it had none.
        x_prev: the workspace's previous accepted solution (n,), NaN when none.
        context: tick, time and phase.
        scenario, strategy, robot, solver: what produced it.
        level: strict-hierarchy level, -1 for a single QP.
        stream: index of the solver workspace within the recording.
        found: the controller accepted x.
        status: the solver's status string.
        objective: :math:`\\tfrac12 x^T P x + q^T x` (NaN without x).
    """

    arrays: Mapping[str, np.ndarray]
    x: np.ndarray
    x_prev: np.ndarray
    context: QpContext
    scenario: str
    strategy: str
    robot: str
    solver: str
    level: int
    stream: int
    found: bool
    status: str
    objective: float

    @property
    def n(self) -> int:
        """Number of variables."""
        return int(self.arrays["q"].shape[0])

    def qpsolvers_arguments(self) -> dict[str, np.ndarray | None]:
        """``P, q, G, h, A, b, lb, ub`` for ``qpsolvers.Problem``, absent parts as None."""
        out: dict[str, np.ndarray | None] = {}
        for key in PROBLEM_KEYS:
            value = self.arrays[key]
            out[key] = value if value.shape[0] else None
        return out


def to_qpsolvers_arrays(problem: QpProblem, tol: float = 0.0) -> dict[str, np.ndarray]:
    """qpsolvers' ``P, q, G, h, A, b, lb, ub`` of a :class:`QpProblem`, as owned dense copies.

    Two-sided rows :math:`l_i \\le C_i x \\le u_i` become two G rows (upper sides first, then
    the negated lower sides), infinite sides are dropped, and the relaxed all-zero rows that
    hold (:math:`0 = b_i` with :math:`|b_i| \\le tol`, :math:`l_i \\le 0 \\le u_i` within tol)
    are dropped; an all-zero row that does not hold is kept, so that the infeasibility stays
    in the recorded problem. Bounds stay ``lb``/``ub`` when every entry is finite; otherwise
    their finite sides become G rows (:math:`x_j \\le ub_j`, then :math:`-x_j \\le -lb_j`)
    and ``lb``/``ub`` have shape (0,): no infinity is left in the arrays (an infinite bound
    times a zero multiplier would make qpsolvers' duality gap NaN).

    Args:
        problem: the QP (not modified).
        tol: how far a zero row may miss 0 and still count as holding [units of the row].
    """
    n = problem.n
    zero_eq, zero_in = problem.zero_rows()
    keep_eq = ~(zero_eq & (np.abs(problem.b) <= tol))
    A, b = problem.A[keep_eq], problem.b[keep_eq]
    C, l, u = problem.C, problem.l, problem.u  # noqa: E741
    holds = zero_in & (l <= tol) & (u >= -tol)
    upper = (u < np.inf) & ~holds
    lower = (l > -np.inf) & ~holds
    G_parts, h_parts = [C[upper], -C[lower]], [u[upper], -l[lower]]
    lb, ub = problem.lb, problem.ub
    if np.isfinite(lb).all() and np.isfinite(ub).all():
        lb_out, ub_out = lb.copy(), ub.copy()
    else:  # a box with free entries: its finite sides become G rows
        eye = np.eye(n)
        has_ub, has_lb = ub < np.inf, lb > -np.inf
        G_parts += [eye[has_ub], -eye[has_lb]]
        h_parts += [ub[has_ub], -lb[has_lb]]
        lb_out, ub_out = np.zeros(0), np.zeros(0)
    return {
        "P": problem.H.copy(),
        "q": problem.g.copy(),
        "G": np.concatenate(G_parts).reshape(-1, n),
        "h": np.concatenate(h_parts),
        "A": A.reshape(-1, n).copy(),
        "b": b.copy(),
        "lb": lb_out,
        "ub": ub_out,
    }


class QpRecorder:
    """Collects the QPs the backends solve while it is active (``with recorder:``).

    Args:
        context: called at each solve for the tick, time and phase (None: the tick is the
            number of solves so far and the phase ``quiet_stance``).
        every: record only the ticks that are multiples of ``every`` [-]; the others still
            update each workspace's last solution (``x_prev``).
        scenario, strategy, robot: stored with every problem.

    Attributes:
        records: the recorded problems, in solve order.
    """

    def __init__(
        self,
        *,
        context: Callable[[], QpContext] | None = None,
        every: int = 1,
        scenario: str = "",
        strategy: str = "",
        robot: str = "",
    ) -> None:
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise WbcError(f"every must be a positive integer, got {every!r}")
        self.context = context
        self.every = every
        self.scenario, self.strategy, self.robot = scenario, strategy, robot
        self.records: list[RecordedQp] = []
        self._streams: dict[int, int] = {}  # id(backend) -> stream index
        self._keep: list[object] = []  # the backends, so that their ids stay unique
        self._last_x: dict[int, np.ndarray] = {}  # stream -> last accepted x
        self._solves = 0
        self._previous: QpRecorder | None = None

    def __enter__(self) -> QpRecorder:
        global _active
        self._previous, _active = _active, self
        return self

    def __exit__(self, *exc: object) -> None:
        global _active
        _active = self._previous

    def capture(self, backend: _Backend, problem: QpProblem, solution: Solution) -> None:
        """Store ``problem`` and ``solution`` (called by :func:`notify`)."""
        stream = self._streams.get(id(backend))
        if stream is None:
            stream = self._streams[id(backend)] = len(self._streams)
            self._keep.append(backend)
        context = (
            self.context()
            if self.context is not None
            else QpContext(tick=self._solves, time=float("nan"), phase=PHASES[0])
        )
        self._solves += 1
        last = self._last_x.get(stream)
        if solution.found:
            self._last_x[stream] = np.array(solution.x)
        if context.tick % self.every:
            return
        n = problem.n
        x_prev = last if last is not None and last.shape == (n,) else np.full(n, np.nan)
        self.records.append(
            RecordedQp(
                arrays=to_qpsolvers_arrays(problem),
                x=np.array(solution.x),
                x_prev=x_prev,
                context=context,
                scenario=self.scenario,
                strategy=self.strategy,
                robot=self.robot,
                solver=solution.solver,
                level=int(getattr(backend, "level", -1)),
                stream=stream,
                found=bool(solution.found),
                status=solution.status,
                objective=float(solution.objective),
            )
        )

    def save(self, path: str | Path) -> Path:
        """Write :attr:`records` to ``path`` (see :func:`save_recording`)."""
        return save_recording(self.records, path)


_active: QpRecorder | None = None


def active_recorder() -> QpRecorder | None:
    """The recorder currently active, if any."""
    return _active


def notify(backend: _Backend, problem: QpProblem, solution: Solution) -> None:
    """Hand a solved problem to the active recorder (a no-op without one)."""
    if _active is not None:
        _active.capture(backend, problem, solution)


def save_recording(records: Iterable[RecordedQp], path: str | Path) -> Path:
    """Write recorded problems to one compressed ``.npz`` (layout in the module docstring).

    Raises:
        WbcError: the folder cannot be written.
    """
    records = list(records)
    path = Path(path)
    data: dict[str, np.ndarray] = {"count": np.array(len(records))}
    ctx = [r.context for r in records]
    data["tick"] = np.array([c.tick for c in ctx], dtype=np.int64)
    data["time"] = np.array([c.time for c in ctx], dtype=float)
    data["push_active"] = np.array([c.push_active for c in ctx], dtype=bool)
    strings: dict[str, list[str]] = {
        "phase": [c.phase for c in ctx],
        "case": [c.case for c in ctx],
        "contact_phase": [c.contact_phase for c in ctx],
        "scenario": [r.scenario for r in records],
        "strategy": [r.strategy for r in records],
        "robot": [r.robot for r in records],
        "solver": [r.solver for r in records],
        "status": [r.status for r in records],
    }
    for key, values in strings.items():
        data[key] = np.array(values, dtype=str) if values else np.zeros(0, dtype="<U1")
    data["level"] = np.array([r.level for r in records], dtype=np.int64)
    data["stream"] = np.array([r.stream for r in records], dtype=np.int64)
    data["found"] = np.array([r.found for r in records], dtype=bool)
    data["objective"] = np.array([r.objective for r in records], dtype=float)
    for k, r in enumerate(records):
        for key in PROBLEM_KEYS:
            data[f"{k:06d}/{key}"] = r.arrays[key]
        data[f"{k:06d}/x"] = r.x
        data[f"{k:06d}/x_prev"] = r.x_prev
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with path.open("wb") as fh:
            np.savez_compressed(fh, **data)  # type: ignore[arg-type]
    except OSError as e:
        raise WbcError(f"cannot write the QP recording {path}: {e.strerror}") from e
    return path


def load_recording(path: str | Path) -> list[RecordedQp]:
    """The problems of a file written by :func:`save_recording`, in their recorded order.

    Raises:
        WbcError: the file is missing, not an ``.npz`` or not a QP recording (one line).
    """
    path = Path(path)
    try:
        z: Any = np.load(path, allow_pickle=False)
    except (OSError, ValueError) as e:
        raise WbcError(f"{path}: cannot read a QP recording ({e})") from e
    with z:
        files = set(z.files)
        required = {"count", "tick", "time", "level", "stream", "found", "objective"}
        required |= {"push_active", "status", *_STR_FIELDS}
        missing = sorted(required - files)
        if missing:
            raise WbcError(f"{path}: not a QP recording (missing {', '.join(missing)})")
        count = int(z["count"])
        meta = {key: z[key] for key in required - {"count"}}
        out = []
        for k in range(count):
            prefix = f"{k:06d}/"
            try:
                arrays = {key: z[prefix + key] for key in PROBLEM_KEYS}
                x, x_prev = z[prefix + "x"], z[prefix + "x_prev"]
            except KeyError as e:
                raise WbcError(f"{path}: problem {k} is incomplete ({e})") from e
            context = QpContext(
                tick=int(meta["tick"][k]),
                time=float(meta["time"][k]),
                phase=str(meta["phase"][k]),
                case=str(meta["case"][k]),
                contact_phase=str(meta["contact_phase"][k]),
                push_active=bool(meta["push_active"][k]),
            )
            out.append(
                RecordedQp(
                    arrays=arrays,
                    x=x,
                    x_prev=x_prev,
                    context=context,
                    scenario=str(meta["scenario"][k]),
                    strategy=str(meta["strategy"][k]),
                    robot=str(meta["robot"][k]),
                    solver=str(meta["solver"][k]),
                    level=int(meta["level"][k]),
                    stream=int(meta["stream"][k]),
                    found=bool(meta["found"][k]),
                    status=str(meta["status"][k]),
                    objective=float(meta["objective"][k]),
                )
            )
    return out
