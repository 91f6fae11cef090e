"""Parameters of the balance controller's failure policy (``controller.failure``).

What the controller does on a tick whose strategy gives no valid torques (a QP not solved, a
solver error, non-finite torques) or whose measured state is not finite
(:class:`wbc.control.failure_policy.FailurePolicy`)::

    controller:
      type: balance
      strategy: wbc_qp
      failure:
        retry_cold: true        # retry once with the warm start dropped
        hold_ticks: 20          # then hold the last valid torques, at most 20 ticks in a row
        safe_mode_ticks: 500    # then gravity compensation with joint damping (null: no end)
        safe_damping: 20.0      # [N m s/rad]
        max_iter: null          # iteration limit of every solver call (null: the solver's)
        time_limit: null        # time limit of every solver call [s] (null: none)

After ``hold_ticks`` held ticks and ``safe_mode_ticks`` safe-mode ticks in a row the controller
stops (``hold_ticks: 0, safe_mode_ticks: 0`` stops at the first failure). A tick whose strategy
succeeds is never changed, and it ends the episode: the counts start again at the next failure.
Every strategy takes the section (``alpha_split`` too: it fails by an exception or non-finite
torques); ``max_iter`` and ``time_limit`` apply to the QP strategies' solvers only.

Both limits stay unset by default: one ``max_iter`` means different things to each solver, and
no single value bounds every solver's call to well under a second without breaking another.
Measured on ``tasks/exo12_wbc_qp.yaml`` (8000 ticks): ProxQP and DAQP accept every tick at
``max_iter: 50``, OSQP accepts none at 100 (its ADMM needs more). ProxQP has no time limit, and
on the QP of a robot hit far beyond its capture limit a call with its own limit (10 000 outer
iterations) ran for minutes; ``max_iter: 50`` bounds such a call to about 0.5 s (the fault
campaign, ``benchmarks/fault_campaign.py``, runs with it). Ctrl-C does not depend on these
limits: ``wbc run`` ends within a second even inside a solver call
(:mod:`wbc.sim.supervisor`).
"""

from __future__ import annotations

from wbc.config.fields import (
    Bool,
    NonNegativeFloat,
    NonNegativeInt,
    PositiveFloat,
    PositiveInt,
    Record,
)

__all__ = ["FailurePolicyParams"]


class FailurePolicyParams(Record):
    """What to do when a tick gives no valid torques (see the module docstring).

    Attributes:
        retry_cold: on a failure, drop the strategy's warm start (its ``reset_warm_start()``,
            when it has one) and compute the tick once more.
        hold_ticks: then apply the last valid torques again, for at most this many ticks in a
            row [ticks] (0: never hold).
        safe_mode_ticks: then the safe mode, :math:`\\tau = g_j(q) - D \\dot q_j`, for at most
            this many ticks in a row [ticks], before the controller stops; None: until the end
            of the run (0: never; stop after the holds).
        safe_damping: the safe mode's joint damping D, the same for every actuated joint
            [N m s/rad].
        max_iter: iteration limit of every solver call of the QP strategies [-]; None: the
            solver's own limit.
        time_limit: time limit of every solver call of the QP strategies [s]; None: no limit.
    """

    retry_cold: Bool = True
    hold_ticks: NonNegativeInt = 20
    safe_mode_ticks: NonNegativeInt | None = 500
    safe_damping: NonNegativeFloat = 20.0
    max_iter: PositiveInt | None = None
    time_limit: PositiveFloat | None = None
