"""Fault injection: wrappers that corrupt what the controller reads and what the plant receives.

Nothing of the controller or the plant is changed; faults sit on the arrows between them
(DESIGN.md §2), each active over a window of control ticks (:class:`Fault`):

==================  ===========================================================================
``nan_reading``     a joint's measured position (or velocity) reads NaN: the measurement cannot
                    be taken (:class:`~wbc.model.measurement.Measurement` refuses it), as with a
                    real sensor dropout; the runner hands the tick to the failure policy
``frozen_reading``  the joint readings (q and q̇ of every actuated joint) stay at their values of
                    the window's first tick, the base estimate keeps moving
``contact_dropped`` a foot's measured normal force reads 0 (a load cell dropout)
``torque_dropped``  the torque command does not reach the motors: the plant gets zeros
``solver_failure``  every strategy call raises :class:`~wbc.exceptions.SolverError`
                    (:class:`SolverFailureInjector`, wrapping the controller's strategy)
==================  ===========================================================================

A physical foot lift is a push (an upward force on the foot's body), scheduled like any push.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from wbc.exceptions import SolverError
from wbc.model.measurement import Measurement
from wbc.plant.mujoco_plant import MujocoPlant, PlantState

__all__ = [
    "FAULT_KINDS",
    "Fault",
    "FaultKind",
    "FaultyPlant",
    "SolverFailureInjector",
]

FaultKind = Literal[
    "nan_reading", "frozen_reading", "contact_dropped", "torque_dropped", "solver_failure"
]
FAULT_KINDS: tuple[str, ...] = (
    "nan_reading",
    "frozen_reading",
    "contact_dropped",
    "torque_dropped",
    "solver_failure",
)


@dataclass(frozen=True)
class Fault:
    """One fault over the control ticks ``[start, start + ticks)``.

    Attributes:
        kind: see the module docstring.
        start: first tick (0 = the run's first) [-].
        ticks: window length [ticks].
        index: the joint (``nan_reading``; controller order) or the foot (``contact_dropped``;
            0 left, 1 right); unused otherwise.
        velocity: ``nan_reading`` on the joint's velocity instead of its position.
    """

    kind: FaultKind
    start: int
    ticks: int
    index: int = 0
    velocity: bool = False

    def active(self, tick: int) -> bool:
        """The fault is on at control tick ``tick``."""
        return self.start <= tick < self.start + self.ticks


class FaultyPlant:
    """A :class:`~wbc.plant.mujoco_plant.MujocoPlant` seen through faulty sensors and a faulty
    command link; everything else (time, pushes, applied impulse, state) is the plant's.

    Args:
        plant: the plant.
        faults: the measurement and command faults (``solver_failure`` ones are ignored here).
        on_step: called with the plant after every step (a test's or a campaign's monitor).

    Attributes:
        injected: ticks on which each fault kind acted [-].
    """

    def __init__(
        self,
        plant: MujocoPlant,
        faults: Sequence[Fault],
        on_step: Callable[[MujocoPlant], None] | None = None,
    ) -> None:
        self.plant = plant
        self.faults = tuple(faults)
        self.on_step = on_step
        self.injected: dict[str, int] = dict.fromkeys(FAULT_KINDS, 0)
        self._frozen: dict[int, tuple[np.ndarray, np.ndarray]] = {}
        self._zero = np.zeros(len(plant.tau_max))

    def __getattr__(self, name: str) -> Any:
        return getattr(self.plant, name)

    @property
    def tick(self) -> int:
        """The control tick about to run [-]."""
        return round(self.plant.time / self.plant.period)

    def _active(self, kind: str) -> list[Fault]:
        tick = self.tick
        return [f for f in self.faults if f.kind == kind and f.active(tick)]

    def measure(self) -> Measurement:
        """The plant's measurement with this tick's sensor faults.

        Raises:
            WbcError: a NaN reading (the measurement refuses it, as it would a real one).
        """
        m = self.plant.measure()
        q, v, forces = m.q, m.v, m.foot_normal_forces
        jmap = self.plant.joint_map
        frozen = self._active("frozen_reading")
        if frozen:
            key = frozen[0].start
            if key not in self._frozen:
                self._frozen[key] = (q[jmap.pin_q].copy(), v[jmap.pin_v].copy())
            q, v = q.copy(), v.copy()
            q[jmap.pin_q], v[jmap.pin_v] = self._frozen[key]
            self.injected["frozen_reading"] += 1
        dropped = self._active("contact_dropped")
        if dropped:
            forces = forces.copy()
            for fault in dropped:
                forces[fault.index] = 0.0
            self.injected["contact_dropped"] += 1
        nan = self._active("nan_reading")
        if nan:
            q, v = q.copy(), v.copy()
            for fault in nan:
                if fault.velocity:
                    v[jmap.pin_v[fault.index]] = np.nan
                else:
                    q[jmap.pin_q[fault.index]] = np.nan
            self.injected["nan_reading"] += 1
        if frozen or dropped or nan:
            return Measurement(m.t, q, v, forces)  # raises on the NaN, as a real reading would
        return m

    def step(self, tau: np.ndarray) -> PlantState:
        """One control period; a dropped command reaches the motors as zeros."""
        if self._active("torque_dropped"):
            self.injected["torque_dropped"] += 1
            tau = self._zero
        state = self.plant.step(tau)
        if self.on_step is not None:
            self.on_step(self.plant)
        return state


class SolverFailureInjector:
    """A strategy whose calls fail (raise :class:`~wbc.exceptions.SolverError`) during the
    ``solver_failure`` faults' windows and are the wrapped strategy's otherwise.

    Every other attribute (``reset_warm_start``, ``set_solver_limits``, ...) is the wrapped
    strategy's, so the failure policy treats it as the strategy itself.

    Args:
        strategy: the controller's strategy.
        faults: the faults (only ``solver_failure`` ones act).
        tick: the control tick now (e.g. ``FaultyPlant.tick``).

    Attributes:
        injected: strategy calls that were made to fail [-].
    """

    def __init__(self, strategy: Any, faults: Sequence[Fault], tick: Callable[[], int]) -> None:
        self.strategy = strategy
        self.faults = tuple(f for f in faults if f.kind == "solver_failure")
        self.tick = tick
        self.injected = 0

    def __getattr__(self, name: str) -> Any:
        return getattr(self.strategy, name)

    def compute(self, *args: Any, **kwargs: Any) -> Any:
        """The strategy's result, or :class:`SolverError` inside a failure window."""
        tick = self.tick()
        if any(f.active(tick) for f in self.faults):
            self.injected += 1
            raise SolverError(f"injected solver failure at tick {tick}")
        return self.strategy.compute(*args, **kwargs)
