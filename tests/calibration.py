"""Pins of the settings some tests were sized on, where a preset has since moved on."""

from __future__ import annotations

from wbc.config.strategies import WbcQpConfig
from wbc.config.tasks import WbcQpTasks


def with_default_com_weight(controller: WbcQpConfig) -> WbcQpConfig:
    """A ``wbc_qp`` controller record with its COM task at the default weight (100), not the
    exo12 preset's 1000: the recorded QP sequences, the bench's tiny set and the uncapped
    weight shift were sized at it (each test says what 1000 changes)."""
    tasks = controller.tasks
    com = tasks.com.model_copy(update={"weight": WbcQpTasks().com.weight})
    return controller.model_copy(update={"tasks": tasks.model_copy(update={"com": com})})
