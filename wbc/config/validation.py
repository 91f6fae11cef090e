"""Run a record type on YAML data; report the first mistake as one located line.

Field types (:mod:`wbc.config.fields`) and validators already phrase their mistakes as
:data:`~wbc.config.fields.CONFIG_ERROR_TYPE` errors; the few of pydantic's own error types that
remain (a missing key, a value outside a ``Literal``, a mapping or list of the wrong kind) are
phrased here from the error's type, location and context alone::

    tasks/stand.yaml:12: pushes[0].forse: unknown key; allowed keys: body, point, force, ...
    tasks/stand.yaml:7: control.period: expected a number > 0, got 'fast'
    tasks/stand.yaml:5: stance.layout: 'diagonal' is not a valid layout; allowed: side_by_side, ...
    tasks/stand.yaml:9: pushes[0]: missing required key 'force'
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, TypeVar

from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from wbc.config.fields import CONFIG_ERROR_TYPE, render
from wbc.config.yaml_source import ConfigSource, load_yaml
from wbc.exceptions import ConfigError

__all__ = ["validate"]

ModelT = TypeVar("ModelT", bound=BaseModel)

_MAPPING_TYPES = frozenset({"model_type", "model_attributes_type", "dict_type"})
_LIST_TYPES = frozenset({"tuple_type", "list_type", "iterable_type"})


def validate(
    model_cls: type[ModelT],
    data: object,
    source: ConfigSource,
    *,
    context: Mapping[str, Any] | None = None,
) -> ModelT:
    """Validate YAML data with a record type; report the first mistake with its line.

    Args:
        model_cls: the record type.
        data: plain data read from ``source``.
        source: where the data came from, for the message.
        context: extra validation context; ``"source"`` is always set to ``source``.

    Raises:
        ConfigError: one line ``file:line: key.path: problem[; allowed: ...]``.
    """
    try:
        return model_cls.model_validate(data, context={**(context or {}), "source": source})
    except ValidationError as exc:
        raise _to_config_error(exc.errors(include_url=False)[0], source) from None


def load_file(
    model_cls: type[ModelT],
    path: str | Path,
    *,
    robots: Sequence[str] | None = None,
    solvers: Sequence[str] | None = None,
) -> ModelT:
    """Read a YAML mapping from ``path`` and :func:`validate` it (a scenario, a campaign).

    Args:
        model_cls: the record type.
        path: the YAML file; shown in messages exactly as given.
        robots: robot names to accept (``None``: not checked here).
        solvers: QP solver names to accept (``None``: not checked here).

    Raises:
        ConfigError: one line ``file:line: key.path: problem[; allowed: ...]``.
    """
    data, source = load_yaml(path, mapping=True)
    context = {"robots": robots, "solvers": solvers}
    return validate(model_cls, data, source, context={k: v for k, v in context.items() if v})


def _to_config_error(error: ErrorDetails, source: ConfigSource) -> ConfigError:
    """One pydantic error -> one located :class:`ConfigError`."""
    kind, path, value = error["type"], tuple(error["loc"]), error.get("input")
    ctx: dict[str, Any] = dict(error.get("ctx") or {})
    if kind == CONFIG_ERROR_TYPE:
        return source.error(
            (*path, *ctx.get("key_path", ())),
            str(ctx.get("message", error["msg"])),
            ctx.get("allowed"),
            allowed_label=str(ctx.get("allowed_label", "allowed")),
        )
    noun = path[-1] if path and isinstance(path[-1], str) else "value"
    if kind == "missing":
        if not path:
            return source.error((), "missing required value")
        return source.error(path[:-1], f"missing required key {str(path[-1])!r}")
    if kind == "literal_error":
        allowed = re.findall(r"'([^']*)'", str(ctx.get("expected", "")))
        return source.error(path, f"{render(value)} is not a valid {noun}", allowed)
    if kind in _MAPPING_TYPES:
        return source.error(path, f"expected a mapping, got {render(value)}")
    if kind in _LIST_TYPES:
        return source.error(path, f"expected a list, got {render(value)}")
    if kind in ("value_error", "assertion_error"):
        inner = ctx.get("error")
        return source.error(path, str(inner) if inner is not None else error["msg"])
    return source.error(path, f"{error['msg']}, got {render(value)}")
