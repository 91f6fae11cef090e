"""Run a pydantic schema on YAML data and report the first mistake as one located line.

:func:`validate` validates plain data (from :func:`wbc.config.yaml_source.load_yaml`) with a
pydantic v2 model and turns the first validation error (an unknown key first, since a misspelt
key also shows up as a missing one) into a :class:`~wbc.exceptions.ConfigError` built by
:meth:`ConfigSource.error`::

    tasks/stand.yaml:12: pushes[0].forse: unknown key; allowed keys: body, point, force, ...
    tasks/stand.yaml:7: control.period: expected a number > 0, got 'fast'
    tasks/stand.yaml:5: stance.layout: 'diagonal' is not a valid layout; allowed: side_by_side, ...
    tasks/stand.yaml:9: pushes[0]: missing required key 'force'

To do that it walks the schema's type annotations along pydantic's error location, through
nested models, lists, tuples, dicts, ``Optional`` and (tagged) unions, so it knows which model
a key belongs to (for the list of allowed keys) and what type and constraints a value has (for
"expected ..."). Union member labels that pydantic inserts in locations are dropped from the key
path shown to the user.

Validators that want to point at a key, or to list alternatives, raise
:func:`config_value_error` instead of ``ValueError``; plain ``ValueError`` messages are passed
through at the validator's own location.
"""

from __future__ import annotations

import types
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Annotated, Any, Literal, TypeVar, Union, get_args, get_origin

from annotated_types import Ge, GroupedMetadata, Gt, Le, Lt, MaxLen, MinLen, MultipleOf
from pydantic import BaseModel, Discriminator, Tag, ValidationError
from pydantic.fields import FieldInfo
from pydantic_core import ErrorDetails, PydanticCustomError
from pydantic_core.core_schema import ErrorType

from wbc.config.fields import KeyDiscriminator
from wbc.config.yaml_source import ConfigSource, KeyPath
from wbc.exceptions import ConfigError

__all__ = ["CONFIG_ERROR_TYPE", "config_value_error", "validate"]

ModelT = TypeVar("ModelT", bound=BaseModel)

CONFIG_ERROR_TYPE = "wbc_config"
"""pydantic error type of :func:`config_value_error`."""

_MAX_VALUE_CHARS = 50
_BUILTIN_ERROR_TYPES = frozenset(get_args(ErrorType))


def config_value_error(
    message: str,
    *,
    key_path: KeyPath = (),
    allowed: Iterable[object] | None = None,
    allowed_label: str = "allowed",
) -> PydanticCustomError:
    """Build an error for a validator to raise, pointing at a key below the validated value.

    Example, in a model validator of the scenario (whose location is the document root)::

        raise config_value_error("push ends after the scenario", key_path=("pushes", 2, "start"))

    Args:
        message: what is wrong, without the location.
        key_path: path of the offending key relative to the value being validated (a field
            validator's field, or a model validator's model).
        allowed: valid alternatives, listed after the message.
        allowed_label: the word introducing the alternatives.

    Returns:
        The error; :func:`validate` converts it into a one-line :class:`ConfigError`.
    """
    context: dict[str, Any] = {
        "message": message,
        "key_path": tuple(key_path),
        "allowed_label": allowed_label,
    }
    if allowed is not None:
        context["allowed"] = tuple(allowed)
    return PydanticCustomError(CONFIG_ERROR_TYPE, "{message}", context)


def validate(
    model_cls: type[ModelT],
    data: object,
    source: ConfigSource,
    *,
    context: Mapping[str, Any] | None = None,
) -> ModelT:
    """Validate YAML data with a pydantic model; report the first mistake with its line.

    Args:
        model_cls: the schema, a pydantic model (normally ``extra="forbid", frozen=True``).
        data: plain data read from ``source``.
        source: where the data came from, for the message.
        context: extra validation context; ``"source"`` is always set to ``source``.

    Returns:
        The validated model instance.

    Raises:
        ConfigError: one line ``file:line: key.path: problem[; allowed: ...]``.
    """
    full_context = {**(context or {}), "source": source}
    try:
        return model_cls.model_validate(data, context=full_context)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        if not errors:  # pragma: no cover - pydantic always reports at least one
            raise source.error((), str(exc)) from exc
        raise _to_config_error(_first_error(errors), model_cls, source) from exc


def _first_error(errors: Sequence[ErrorDetails]) -> ErrorDetails:
    """The error to report: the first unknown key if any, else pydantic's first error.

    A misspelt key (``forse:``) makes pydantic report the required key as missing before the
    unknown one; the unknown key is the mistake the user made, and it explains the missing one.
    """
    for error in errors:
        if error["type"] == "extra_forbidden":
            return error
    return errors[0]


# ---------------------------------------------------------------------------------------------
# Walking the schema's annotations along an error location


@dataclass(frozen=True)
class _TypeNode:
    """A type annotation with the metadata (constraints, tags, discriminator) attached to it."""

    annotation: Any
    metadata: tuple[Any, ...] = ()
    discriminator: str | None = None  # key holding the tag of a tagged union
    tagged: bool = False  # pydantic inserts the tag in error locations below this node


def _flatten_metadata(items: Iterable[Any]) -> tuple[tuple[Any, ...], str | None, bool]:
    """Expand ``Field(...)`` and grouped constraints; find a union discriminator."""
    flat: list[Any] = []
    key: str | None = None
    tagged = False
    for item in items:
        if isinstance(item, FieldInfo):
            sub, sub_key, sub_tagged = _flatten_metadata(item.metadata)
            flat.extend(sub)
            if item.discriminator is not None:
                tagged = True
                disc = item.discriminator
                key = disc if isinstance(disc, str) else _discriminator_key(disc)
            key = key or sub_key
            tagged = tagged or sub_tagged
        elif isinstance(item, Discriminator):
            tagged = True
            key = _discriminator_key(item)
        elif isinstance(item, GroupedMetadata) and not isinstance(item, Tag):
            flat.extend(item)
        else:
            flat.append(item)
    return tuple(flat), key, tagged


def _discriminator_key(item: Discriminator | str) -> str | None:
    """The mapping key a discriminator reads, when it can be known."""
    if isinstance(item, str):
        return item
    inner = item.discriminator
    if isinstance(inner, str):
        return inner
    if isinstance(inner, KeyDiscriminator):
        return inner.key
    return None


def _is_union(annotation: Any) -> bool:
    """Whether ``annotation`` is ``Union[...]`` or ``X | Y``."""
    origin = get_origin(annotation)
    return origin is Union or origin is types.UnionType


def _node(
    annotation: Any, metadata: Iterable[Any] = (), discriminator: str | None = None
) -> _TypeNode:
    """Normalise an annotation: strip ``Annotated`` into metadata and ``Optional`` into its type."""
    extra, key, tagged = _flatten_metadata(metadata)
    meta = list(extra)
    key = discriminator or key
    tagged = tagged or discriminator is not None
    while True:
        if get_origin(annotation) is Annotated:
            args = get_args(annotation)
            sub, sub_key, sub_tagged = _flatten_metadata(args[1:])
            annotation = args[0]
            meta.extend(sub)
            key = key or sub_key
            tagged = tagged or sub_tagged
            continue
        if _is_union(annotation):
            members = [arg for arg in get_args(annotation) if arg is not type(None)]
            if len(members) == 1:
                annotation = members[0]
                continue
        break
    return _TypeNode(annotation, tuple(meta), key, tagged)


def _model_of(node: _TypeNode | None) -> type[BaseModel] | None:
    """The model class a node stands for, if any."""
    if node is not None and isinstance(node.annotation, type):
        return node.annotation if issubclass(node.annotation, BaseModel) else None
    return None


def _tags_of(member: _TypeNode, key: str | None) -> tuple[str, ...]:
    """Tags that select a union member: its ``Tag``, or its discriminator field's literals."""
    tags = tuple(str(item.tag) for item in member.metadata if isinstance(item, Tag))
    if tags:
        return tags
    model = _model_of(member)
    if model is not None and key is not None and key in model.model_fields:
        field = _node(model.model_fields[key].annotation)
        if get_origin(field.annotation) is Literal:
            return tuple(str(value) for value in get_args(field.annotation))
    return ()


def _members(node: _TypeNode) -> list[_TypeNode]:
    """The members of a union node (one member for a collapsed single-member tagged union)."""
    if _is_union(node.annotation):
        return [_node(arg) for arg in get_args(node.annotation) if arg is not type(None)]
    return [node]


def _all_tags(node: _TypeNode) -> list[str]:
    """Every tag accepted by a tagged union node."""
    return [tag for member in _members(node) for tag in _tags_of(member, node.discriminator)]


def _select(node: _TypeNode, label: str | int) -> _TypeNode | None:
    """The union member that pydantic labelled ``label`` in an error location."""
    for member in _members(node):
        name = getattr(member.annotation, "__name__", None)
        if str(label) in _tags_of(member, node.discriminator) or (name and name == label):
            # the label is consumed: below it, keys of the member follow
            return replace(member, tagged=False) if member is node else member
    return None


def _is_selector(node: _TypeNode | None) -> bool:
    """Whether the next location element below ``node`` is a union label, not a key."""
    if node is None:
        return False
    return node.tagged or _is_union(node.annotation)


def _field_node(model: type[BaseModel], key: str) -> _TypeNode | None:
    """The node of a model's field named ``key`` (by name or alias)."""
    for name, info in model.model_fields.items():
        if key in (name, info.alias):
            return _node(info.annotation, info.metadata, _discriminator_key_of_field(info))
    return None


def _discriminator_key_of_field(info: FieldInfo) -> str | None:
    """The discriminator key declared on a model field, if any."""
    if info.discriminator is None:
        return None
    return _discriminator_key(info.discriminator)


def _child(node: _TypeNode | None, key: str | int) -> _TypeNode | None:
    """The node of the value at ``key`` inside a value of type ``node``."""
    if node is None:
        return None
    model = _model_of(node)
    if model is not None:
        return _field_node(model, key) if isinstance(key, str) else None
    origin = get_origin(node.annotation)
    args = get_args(node.annotation)
    if origin is tuple:
        if len(args) == 2 and args[1] is Ellipsis:
            return _node(args[0])
        if isinstance(key, int) and 0 <= key < len(args):
            return _node(args[key])
        return None
    if origin in (list, set, frozenset) or _is_abc(origin, Sequence):
        return _node(args[0]) if args else None
    if origin is dict or _is_abc(origin, Mapping):
        return _node(args[1]) if len(args) == 2 else None
    return None


def _is_abc(origin: Any, abc: type) -> bool:
    """Whether a generic origin is (a subclass of) an abstract collection type."""
    return isinstance(origin, type) and issubclass(origin, abc) and origin is not str


def _resolve(
    model_cls: type[BaseModel], loc: Sequence[str | int]
) -> tuple[KeyPath, list[_TypeNode | None]]:
    """Follow an error location through the schema.

    Returns:
        The key path as the user sees it (union labels removed) and, for each of its prefixes
        (the root first), the type node of the value there (``None`` where unknown).
    """
    node: _TypeNode | None = _node(model_cls)
    path: list[str | int] = []
    nodes: list[_TypeNode | None] = [node]
    for element in loc:
        if node is not None and _is_selector(node):
            node = _select(node, element)
            nodes[-1] = node
            continue
        path.append(element)
        node = _child(node, element)
        nodes.append(node)
    return tuple(path), nodes


# ---------------------------------------------------------------------------------------------
# Describing types and values


_PLURALS = {
    "a number": "numbers",
    "an integer": "integers",
    "a string": "strings",
    "a non-empty string": "non-empty strings",
    "true or false": "booleans",
    "a mapping": "mappings",
    "a list": "lists",
}


def _number(value: object) -> str:
    """A bound as written in YAML (``0``, ``0.5``, ``1e-06``)."""
    return f"{value:g}" if isinstance(value, float) else str(value)


def _constraints(metadata: Iterable[Any]) -> list[str]:
    """Numeric bounds and lengths in words: ``> 0``, ``>= 1``, ``with at least 2 items``."""
    words: list[str] = []
    for item in metadata:
        if isinstance(item, Gt):
            words.append(f"> {_number(item.gt)}")
        elif isinstance(item, Ge):
            words.append(f">= {_number(item.ge)}")
        elif isinstance(item, Lt):
            words.append(f"< {_number(item.lt)}")
        elif isinstance(item, Le):
            words.append(f"<= {_number(item.le)}")
        elif isinstance(item, MultipleOf):
            words.append(f"multiple of {_number(item.multiple_of)}")
    return words


def _length(metadata: Iterable[Any]) -> tuple[int | None, int | None]:
    """Minimum and maximum lengths declared in the metadata."""
    low: int | None = None
    high: int | None = None
    for item in metadata:
        if isinstance(item, MinLen):
            low = item.min_length
        elif isinstance(item, MaxLen):
            high = item.max_length
    return low, high


def _describe(node: _TypeNode | None) -> str:
    """What a value of this type looks like in YAML, e.g. ``a number > 0``."""
    if node is None:
        return "a different value"
    annotation = node.annotation
    origin = get_origin(annotation)
    args = get_args(annotation)
    low, high = _length(node.metadata)
    if annotation is bool:
        base = "true or false"
    elif annotation is int:
        base = "an integer"
    elif annotation is float:
        base = "a number"
    elif annotation is str:
        base = "a non-empty string" if low is not None and low >= 1 else "a string"
    elif origin is Literal:
        return "one of " + ", ".join(str(value) for value in args)
    elif _model_of(node) is not None or origin is dict or _is_abc(origin, Mapping):
        base = "a mapping"
    elif origin is tuple and not (len(args) == 2 and args[1] is Ellipsis):
        items = {_describe(_node(arg)) for arg in args}
        what = _plural(items.pop()) if len(items) == 1 else "items"
        base = f"a list of {len(args)} {what}"
    elif origin in (tuple, list, set, frozenset) or _is_abc(origin, Sequence):
        base = f"a list of {_plural(_describe(_node(args[0])))}" if args else "a list"
        if low is not None and high is not None and low == high:
            base = f"a list of {low} {_plural(_describe(_node(args[0])))}" if args else base
        elif low is not None:
            base += f" with at least {low} item{'s' if low != 1 else ''}"
        elif high is not None:
            base += f" with at most {high} item{'s' if high != 1 else ''}"
    elif _is_union(annotation) or node.tagged:
        members = _members(node)
        if node.tagged and _model_of(members[0]) is not None:
            base = "a mapping"
        else:
            base = " or ".join(dict.fromkeys(_describe(member) for member in members))
    else:
        base = getattr(annotation, "__name__", str(annotation))
    words = _constraints(node.metadata)
    return f"{base} {' and '.join(words)}" if words else base


def _plural(description: str) -> str:
    """``a number > 0`` -> ``numbers > 0``; unknown descriptions become ``items``."""
    for singular, plural in _PLURALS.items():
        if description == singular or description.startswith(singular + " "):
            return plural + description[len(singular) :]
    return "items"


def _render(value: object) -> str:
    """A short, one-line rendering of a user's value, YAML-flavoured."""
    if value is None:
        return "an empty value"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        if len(value) > _MAX_VALUE_CHARS:
            return repr(value[:_MAX_VALUE_CHARS]) + "..."
        return repr(value)
    if isinstance(value, int | float):
        return repr(value)
    if isinstance(value, dict | BaseModel):
        return "a mapping"
    if isinstance(value, list | tuple):
        text = "[" + ", ".join(_render(item) for item in value) + "]"
        if len(text) <= _MAX_VALUE_CHARS and not any(isinstance(v, dict) for v in value):
            return text
        return f"a list of {len(value)} item{'s' if len(value) != 1 else ''}"
    return repr(value)[:_MAX_VALUE_CHARS]


def _allowed_keys(node: _TypeNode | None) -> list[str] | None:
    """The keys a mapping of this type may contain, in schema order."""
    model = _model_of(node)
    if model is None:
        return None
    return [info.alias or name for name, info in model.model_fields.items()]


def _noun(path: KeyPath) -> str:
    """What the value at ``path`` is called: its key, or ``value`` for a list item."""
    if path and isinstance(path[-1], str):
        return path[-1]
    return "value"


# ---------------------------------------------------------------------------------------------
# One pydantic error -> one ConfigError


def _to_config_error(
    error: ErrorDetails, model_cls: type[BaseModel], source: ConfigSource
) -> ConfigError:
    """Convert one pydantic error into a located one-line :class:`ConfigError`."""
    kind = error["type"]
    ctx: dict[str, Any] = dict(error.get("ctx") or {})
    value = error.get("input")
    path, nodes = _resolve(model_cls, error["loc"])
    node = nodes[-1]
    parent = nodes[-2] if len(nodes) >= 2 else None

    if kind == CONFIG_ERROR_TYPE:
        return source.error(
            (*path, *ctx.get("key_path", ())),
            str(ctx.get("message", error["msg"])),
            ctx.get("allowed"),
            allowed_label=str(ctx.get("allowed_label", "allowed")),
        )
    if kind == "extra_forbidden":
        return source.error(
            path, "unknown key", _allowed_keys(parent), allowed_label="allowed keys"
        )
    if kind == "missing":
        if not path:
            return source.error((), "missing required value")
        if isinstance(path[-1], int):  # a fixed-length tuple given too few items
            return source.error(path[:-1], f"expected {_describe(parent)}, got {_render(value)}")
        return source.error(path[:-1], f"missing required key {str(path[-1])!r}")
    if kind == "literal_error":
        if node is not None and get_origin(node.annotation) is Literal:
            allowed: list[str] = [str(item) for item in get_args(node.annotation)]
        else:
            allowed = [part.strip(" '\"") for part in str(ctx.get("expected", "")).split(",")]
        return source.error(path, f"{_render(value)} is not a valid {_noun(path)}", allowed)
    if kind == "union_tag_invalid":
        key = node.discriminator if node is not None and node.discriminator else "type"
        tags = _all_tags(node) if node is not None else []
        tag = value.get(key, ctx.get("tag")) if isinstance(value, dict) else ctx.get("tag")
        message = f"{_render(tag)} is not a valid {key}"
        return source.error((*path, key), message, tags or None)
    if kind == "union_tag_not_found":
        if isinstance(value, dict):
            key = node.discriminator if node is not None and node.discriminator else "type"
            tags = _all_tags(node) if node is not None else []
            return source.error(path, f"missing required key {key!r}", tags or None)
        return source.error(path, f"expected a mapping, got {_render(value)}")
    if kind not in _BUILTIN_ERROR_TYPES:  # a validator's own PydanticCustomError
        return source.error(path, error["msg"])
    if kind in ("value_error", "assertion_error"):
        inner = ctx.get("error")
        message = str(inner) if inner is not None else error["msg"]
        return source.error(path, message or f"invalid {_noun(path)}")
    if kind == "finite_number":
        return source.error(path, f"expected a finite number, got {_render(value)}")
    if node is not None and not kind.startswith("union_"):
        return source.error(path, f"expected {_describe(node)}, got {_render(value)}")
    return source.error(path, f"{error['msg']}, got {_render(value)}")
