"""Why a strategy's QP failed: the constraint rows most violated at the solver's last iterate,
named by the YAML keys that shape them.

A failed solve of a whole-body QP usually means that the constraints cannot all hold: torque
limits too small to carry the weight, a friction cone or a minimum normal force the contact
cannot give, an acceleration bound. When the solver returns an iterate (ProxQP, OSQP do; DAQP
reports infeasibility without one), :func:`violated_records` measures every record of the
assembled problem at it (:meth:`~wbc.qp.problem.QpAssembler.check`: the largest violation of
each record's rows, in that record's units — N, N m, m/s²) and the variable bounds block by
block, and names the worst few by their key in the scenario file.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from wbc.qp.layout import VariableLayout
from wbc.qp.problem import QpAssembler

__all__ = ["RECORD_KEYS", "violated_records"]

#: Record-name prefix (the formulation's names; a trailing digit is the foot) → its YAML key.
RECORD_KEYS: tuple[tuple[str, str], ...] = (
    ("dynamics", "the floating-base dynamics [the robot model; no key]"),
    ("contact", "controller.tasks.foot_contact.hard"),
    ("cwc", "controller.constraints.contact_wrench_cone"),
)


def violated_records(
    assembler: QpAssembler,
    layout: VariableLayout,
    x: np.ndarray,
    feet: Sequence[str],
    bound_keys: Mapping[str, str],
    *,
    count: int = 3,
    tolerance: float = 1e-6,
) -> str:
    """One clause naming the records most violated at ``x`` (the last assembled problem).

    Args:
        assembler: the strategy's assembler (its last :meth:`~QpAssembler.assemble` is what the
            solver saw).
        layout: its variable layout.
        x: the solver's last iterate (n,), NaN when it returned none.
        feet: sole frame names, foot order (a record ``cwc1`` is the second foot's cone).
        bound_keys: layout block → the YAML key of its bounds (``tau`` → torque limits).
        count: how many records to name.
        tolerance: smallest violation named [the record's units].

    Returns:
        e.g. ``"most violated at the solver's last iterate: controller.constraints.torque_limits
        (bounds on tau: 41.2), ..."``, or why nothing can be said.
    """
    if x is None or x.shape != (layout.size,) or not bool(np.all(np.isfinite(x))):
        return "the solver returned no iterate to measure the constraints at"
    residuals = assembler.check(x)
    items: list[tuple[float, str]] = []
    for name, value in {**residuals.equalities, **residuals.inequalities}.items():
        key = name
        for prefix, yaml_key in RECORD_KEYS:
            if name.startswith(prefix):
                suffix = name[len(prefix) :]
                foot = (
                    f" of {feet[int(suffix)]}"
                    if suffix.isdigit() and int(suffix) < len(feet)
                    else ""
                )
                key = f"{yaml_key}{foot}"
                break
        items.append((value, f"{key} ({name}: {value:.3g})"))
    problem = assembler.problem
    for block, yaml_key in bound_keys.items():
        if block not in layout.names:
            continue
        rows = layout.slice(block)
        over = np.maximum(problem.lb[rows] - x[rows], x[rows] - problem.ub[rows])
        value = float(np.max(over, initial=0.0))
        items.append((value, f"{yaml_key} (bounds on {block}: {value:.3g})"))
    worst = sorted((item for item in items if item[0] > tolerance), reverse=True)[:count]
    if not worst:
        return f"no constraint violated by more than {tolerance:g} at the solver's last iterate"
    return "most violated at the solver's last iterate: " + ", ".join(text for _, text in worst)
