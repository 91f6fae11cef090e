"""Robot registry: names to :class:`RobotDescription`.

Importing this module reads no model file; descriptions build their models on demand.
"""

from __future__ import annotations

from wbc.exceptions import ModelError
from wbc.model.description import RobotDescription
from wbc.model.exo12 import EXO12
from wbc.model.talos_legs import TALOS_LEGS

__all__ = ["ROBOTS", "get_description", "robot_names"]

ROBOTS: dict[str, RobotDescription] = {d.name: d for d in (EXO12, TALOS_LEGS)}


def robot_names() -> tuple[str, ...]:
    """Registered robot names, sorted."""
    return tuple(sorted(ROBOTS))


def get_description(name: str) -> RobotDescription:
    """Description of robot ``name``.

    Raises:
        ModelError: unknown name; the message lists the registered robots.
    """
    try:
        return ROBOTS[name]
    except KeyError:
        raise ModelError(
            f"unknown robot {name!r}; robots are: {', '.join(robot_names())}"
        ) from None
