"""Field types and the record base of every parameter and configuration record.

Scalars are *strict*: YAML already types numbers, booleans and strings, so ``period: fast`` or
``kp: "800"`` is a mistake to report, not a value to coerce (an integer is accepted where a float
is expected). Numbers are finite and at most :data:`MAX_MAGNITUDE` in magnitude. Bounds are
``annotated_types`` constraints on the field, and each field type carries the words that describe
it, so a mistake reads ``expected a number > 0, got 'fast'`` without re-walking annotations: the
type's own wrap validator turns pydantic's error at that value into a :data:`CONFIG_ERROR_TYPE`
error with that text.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from datetime import date
from typing import Annotated, Any, ClassVar, Union

from annotated_types import Ge, Gt, Le, Lt
from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Discriminator,
    Field,
    Strict,
    Tag,
    ValidationError,
    WrapValidator,
    model_validator,
)
from pydantic_core import PydanticCustomError

CONFIG_ERROR_TYPE = "wbc_config"
"""pydantic error type of every message built here; its context holds ``message``,
``key_path`` (below the error's location), ``allowed`` and ``allowed_label``."""

_MAX_VALUE_CHARS = 50

MAX_MAGNITUDE = 1e9
"""Largest magnitude of any number in a configuration. The largest real quantities are far
below it (pushes of a few kN, task weights of 1e4, gains of 1e3, a run of an hour); beyond it a
number is a typing mistake, and it breaks what uses it: ``1e308`` overflowed to inf in the QP's
squared costs and hung ProxQP (``f_min``), overflowed the tick count (``duration``,
``settle_time``) or the stance IK (``stance.width``); and an integer above 2**31 does not fit
the C ``int`` of a solver's settings (``max_iter``)."""


def config_value_error(
    message: str,
    *,
    key_path: tuple[str | int, ...] = (),
    allowed: Iterable[object] | None = None,
    allowed_label: str = "allowed",
) -> PydanticCustomError:
    """An error for a validator to raise: ``message`` about ``key_path`` (below the validated
    value), followed by ``allowed_label: allowed...`` when alternatives are given."""
    context = {"message": message, "key_path": tuple(key_path), "allowed_label": allowed_label}
    if allowed is not None:
        context["allowed"] = tuple(str(item) for item in allowed)
    return PydanticCustomError(CONFIG_ERROR_TYPE, "{message}", context)


def render(value: object) -> str:
    """A short, one-line, YAML-flavoured rendering of a user's value."""
    if value is None:
        return "an empty value"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return repr(value[:_MAX_VALUE_CHARS]) + ("..." if len(value) > _MAX_VALUE_CHARS else "")
    if isinstance(value, date):  # YAML reads 2026-01-01 as a date
        return f"the date {value.isoformat()}"
    if isinstance(value, Mapping | BaseModel):
        return "a mapping"
    if isinstance(value, list | tuple):
        text = "[" + ", ".join(render(item) for item in value) + "]"
        if len(text) <= _MAX_VALUE_CHARS and not any(isinstance(v, Mapping) for v in value):
            return text
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    return repr(value)[:_MAX_VALUE_CHARS]


def expect(description: str) -> WrapValidator:
    """Report any mistake at this value (not below it) as ``expected DESCRIPTION, got VALUE``.

    Errors already in our words, and errors located below the value (a key of an item), pass
    through unchanged; a fixed-length list given too few items counts as a mistake at the value.
    """

    def wrap(value: Any, handler: Callable[[Any], Any]) -> Any:
        try:
            return handler(value)
        except ValidationError as exc:
            first = exc.errors(include_url=False)[0]
            loc, kind = first["loc"], first["type"]
            too_few = len(loc) == 1 and isinstance(loc[0], int) and kind == "missing"
            if kind == CONFIG_ERROR_TYPE or (loc and not too_few):
                raise
            if kind == "finite_number":
                raise config_value_error(f"expected a finite number, got {render(value)}") from None
            raise config_value_error(f"expected {description}, got {render(value)}") from None

    return WrapValidator(wrap)


def _check_magnitude(value: float) -> float:
    """Refuse a number above :data:`MAX_MAGNITUDE` in magnitude."""
    if abs(value) > MAX_MAGNITUDE:
        raise config_value_error(
            f"{render(value)} is out of range; numbers in a scenario are at most "
            f"{MAX_MAGNITUDE:g} in magnitude"
        )
    return value


def _bounds(table: Iterable[tuple[type, str, float | None]], noun: str) -> tuple[list[Any], str]:
    """The ``annotated_types`` bounds given in ``table`` and the words for them."""
    given = [(kind, f"{op} {bound:g}", bound) for kind, op, bound in table if bound is not None]
    text = f"{noun} " + " and ".join(words for _, words, _ in given)
    return [kind(bound) for kind, _, bound in given], text.strip()


def number(
    *,
    gt: float | None = None,
    ge: float | None = None,
    lt: float | None = None,
    le: float | None = None,
) -> Any:
    """A finite float field with bounds, e.g. ``number(gt=0)`` ("a number > 0")."""
    table = ((Gt, ">", gt), (Ge, ">=", ge), (Lt, "<", lt), (Le, "<=", le))
    bounds, text = _bounds(table, "a number")
    return Annotated[
        float,
        Strict(),
        Field(allow_inf_nan=False),
        *bounds,
        AfterValidator(_check_magnitude),
        expect(text),
    ]


def integer(*, ge: int | None = None, le: int | None = None) -> Any:
    """An integer field with bounds, e.g. ``integer(ge=1)`` ("an integer >= 1")."""
    bounds, text = _bounds(((Ge, ">=", ge), (Le, "<=", le)), "an integer")
    return Annotated[int, Strict(), *bounds, AfterValidator(_check_magnitude), expect(text)]


Float = number()
PositiveFloat = number(gt=0)
NonNegativeFloat = number(ge=0)
Fraction = number(gt=0, le=1)
PositiveInt = integer(ge=1)
NonNegativeInt = integer(ge=0)
Bool = Annotated[bool, Strict(), expect("true or false")]
Name = Annotated[str, Strict(), Field(min_length=1), expect("a non-empty string")]
Vector3 = Annotated[tuple[Float, Float, Float], expect("a list of 3 numbers")]
"""Three finite numbers, written as a YAML list ``[x, y, z]``."""


class Record(BaseModel):
    """Base of every parameter and configuration record: frozen, typed, unknown keys rejected.

    An unknown key is reported with the keys the record takes (:meth:`unknown_key_error`, which
    a record overrides to say more, e.g. which strategy a misplaced key belongs to).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

    @classmethod
    def unknown_key_error(cls, key: str) -> PydanticCustomError:
        """The error for ``key``, which this record does not take."""
        return config_value_error(
            "unknown key", key_path=(key,), allowed=cls.model_fields, allowed_label="allowed keys"
        )

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data: Any) -> Any:
        """Reject the first key that is not a field (before pydantic reports it as missing)."""
        if isinstance(data, Mapping):
            for key in data:
                if key not in cls.model_fields:
                    raise cls.unknown_key_error(str(key))
        return data


class Section(Record):
    """A named collection of records of one strategy (its tasks, its constraints).

    A key that is no member is reported with the members, and with the strategy that has it
    when another one does: ``'posture' is a task of strategy wbc_qp, not of wrench_qp``.
    """

    strategy: ClassVar[str] = ""
    kind: ClassVar[str] = ""
    _registry: ClassVar[dict[str, list[type[Section]]]] = {}

    def __init_subclass__(cls, *, strategy: str = "", kind: str = "", **kwargs: Any) -> None:
        """Register the section under its kind (``task``, ``constraint``)."""
        super().__init_subclass__(**kwargs)
        cls.strategy, cls.kind = strategy, kind
        Section._registry.setdefault(kind, []).append(cls)

    @model_validator(mode="before")
    @classmethod
    def _empty_is_default(cls, data: Any) -> Any:
        """An empty section (``tasks:``) keeps every default."""
        return {} if data is None else data

    @classmethod
    def unknown_key_error(cls, key: str) -> PydanticCustomError:
        """Name the members, and the strategy that has ``key`` if another one does."""
        owners = [s.strategy for s in Section._registry[cls.kind] if key in s.model_fields]
        if owners:
            message = f"{key!r} is a {cls.kind} of strategy {' and '.join(owners)}, not of "
        else:
            message = f"{key!r} is not a {cls.kind} of strategy "
        return config_value_error(
            message + cls.strategy,
            key_path=(key,),
            allowed=cls.model_fields,
            allowed_label=f"allowed {cls.kind}s",
        )


def tagged_union(key: str, members: Mapping[str, type[Record]], default: str | None) -> Any:
    """A union of records chosen by the value of ``key`` (``default`` when the key is absent).

    pydantic puts the chosen tag in error locations; the wrap validator removes it, so the key
    path a user reads is the file's (``controller.tasks.com``, not ``controller.wbc_qp.tasks``).
    """

    def tag_of(value: Any) -> Any:
        if isinstance(value, Mapping):
            return value.get(key, default)
        return getattr(value, key, None)

    def strip(value: Any, handler: Callable[[Any], Any]) -> Any:
        try:
            return handler(value)
        except ValidationError as exc:
            error = exc.errors(include_url=False)[0]  # the one a user is shown
            loc, kind, ctx = error["loc"], error["type"], error.get("ctx") or {}
            if kind == "union_tag_invalid":
                message, path = f"{render(tag_of(value))} is not a valid {key}", (key,)
                raise config_value_error(message, key_path=path, allowed=members) from None
            if kind == "union_tag_not_found" and isinstance(value, Mapping):
                raise config_value_error(f"missing required key {key!r}", allowed=members) from None
            if kind == "union_tag_not_found":
                raise config_value_error(f"expected a mapping, got {render(value)}") from None
            inner = PydanticCustomError(kind, "{_msg}", {**ctx, "_msg": error["msg"]})
            loc = loc[1:] if loc and loc[0] in members else loc
            line = {"type": inner, "loc": loc, "input": error["input"]}
            raise ValidationError.from_exception_data(exc.title, [line]) from None  # type: ignore[list-item]

    union = Union[tuple(Annotated[record, Tag(name)] for name, record in members.items())]  # noqa: UP007
    return Annotated[union, Discriminator(tag_of), WrapValidator(strip)]


__all__ = [
    "CONFIG_ERROR_TYPE",
    "MAX_MAGNITUDE",
    "Bool",
    "Float",
    "Fraction",
    "Name",
    "NonNegativeFloat",
    "NonNegativeInt",
    "PositiveFloat",
    "PositiveInt",
    "Record",
    "Section",
    "Vector3",
    "config_value_error",
    "expect",
    "integer",
    "number",
    "render",
    "tagged_union",
]
