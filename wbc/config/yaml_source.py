"""YAML loading that remembers the line of every key.

:func:`load_yaml` reads a file with a :class:`yaml.SafeLoader` subclass into plain data (dicts,
lists, scalars) and a :class:`ConfigSource`: the path and the 1-based line of every mapping key
and list item, by key path (``("pushes", 0, "body")``), so that any later stage can report a
mistake as ``tasks/stand.yaml:12: pushes[0].forse: unknown key; ...`` with
:meth:`ConfigSource.error`. Beyond PyYAML's safe loader it rejects a key written twice in one
mapping, keeps keys as written (``on:`` stays the string ``"on"``), reads YAML 1.2 floats
(``1e-3``) as numbers, and refuses aliases that expand to more than
:data:`MAX_EXPANDED_VALUES` values (a few hundred bytes can otherwise expand to billions).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from wbc.exceptions import ConfigError

__all__ = ["MAX_EXPANDED_VALUES", "ConfigSource", "KeyPath", "format_key_path", "load_yaml"]

KeyPath = tuple[str | int, ...]
"""Location of a value in a document: mapping keys (``str``) and list indices (``int``)."""

MAX_EXPANDED_VALUES = 100_000
"""Most values a document may hold once its aliases are expanded."""

_PLAIN_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_-]*$")
_MAX_ALLOWED_SHOWN = 40


def format_key_path(key_path: KeyPath) -> str:
    """``("pushes", 0, "body")`` -> ``"pushes[0].body"``; other keys quoted (``a['my key']``)."""
    text = ""
    for part in key_path:
        if isinstance(part, int):
            text += f"[{part}]"
        elif _PLAIN_KEY.match(part):
            text += f".{part}" if text else part
        else:
            text += f"[{part!r}]"
    return text


def _one_line(text: str) -> str:
    return re.sub(r"\s*[\r\n]+\s*", " ", text).strip()


@dataclass(frozen=True)
class ConfigSource:
    """Where a document came from, and the line of each key path in it.

    Attributes:
        path: the file as the user named it (shown verbatim in messages).
        lines: 1-based line of every mapping key and list item; ``()`` is the document's.
    """

    path: Path
    lines: Mapping[KeyPath, int] = field(default_factory=dict, hash=False, compare=False)

    def __post_init__(self) -> None:
        """Freeze the line table."""
        object.__setattr__(self, "lines", MappingProxyType(dict(self.lines)))

    def line_of(self, key_path: KeyPath) -> int | None:
        """Line of ``key_path`` or of its nearest ancestor in the file; ``None`` if none is."""
        path = tuple(key_path)
        while path not in self.lines and path:
            path = path[:-1]
        return self.lines.get(path)

    def error(
        self,
        key_path: KeyPath,
        message: str,
        allowed: Iterable[object] | None = None,
        *,
        allowed_label: str = "allowed",
    ) -> ConfigError:
        """The one-line error ``file:line: key.path: message; allowed: a, b`` (not raised).

        Args:
            key_path: where the mistake is; ``()`` for the document as a whole.
            message: what is wrong, without the location.
            allowed: the valid alternatives, listed after the message when given.
            allowed_label: the words introducing them (e.g. ``"allowed keys"``).
        """
        line = self.line_of(key_path)
        where = f"{self.path}:{line}" if line is not None else f"{self.path}"
        rendered = format_key_path(tuple(key_path))
        text = f"{where}: {rendered}: {message}" if rendered else f"{where}: {message}"
        if allowed is not None:
            names = [str(item) for item in allowed]
            shown = ", ".join(names[:_MAX_ALLOWED_SHOWN]) if names else "(none)"
            if len(names) > _MAX_ALLOWED_SHOWN:
                shown += f", ... ({len(names) - _MAX_ALLOWED_SHOWN} more)"
            text += f"; {allowed_label}: {shown}"
        return ConfigError(_one_line(text))


class _LineLoader(yaml.SafeLoader):
    """A SafeLoader that builds plain data reached by key path, recording lines on the way."""

    def __init__(self, stream: str, name: str) -> None:
        super().__init__(stream)
        self.name = name
        self.lines: dict[KeyPath, int] = {}
        self._built: dict[int, Any] = {}  # node id -> value (an alias reuses it)
        self._sizes: dict[int, int] = {}  # node id -> values it holds, aliases expanded

    def fail(self, node: Node, key_path: KeyPath, message: str) -> ConfigError:
        return ConfigSource(Path(self.name), {key_path: node.start_mark.line + 1}).error(
            key_path, message
        )

    def size(self, node: Node, active: frozenset[int] = frozenset()) -> int:
        """Values below ``node`` with aliases expanded (memoised); a cycle is an error."""
        if id(node) in active:
            raise self.fail(node, (), "recursive YAML alias")
        if id(node) not in self._sizes:
            inner = active | {id(node)}
            children: list[Node] = []
            if isinstance(node, MappingNode):
                children = [child for pair in node.value for child in pair]
            elif isinstance(node, SequenceNode):
                children = list(node.value)
            self._sizes[id(node)] = 1 + sum(self.size(child, inner) for child in children)
        return self._sizes[id(node)]

    def build(self, node: Node, key_path: KeyPath) -> Any:
        """The plain value of ``node`` at ``key_path``."""
        if id(node) in self._built:
            return self._built[id(node)]
        if isinstance(node, MappingNode) and node.tag == "tag:yaml.org,2002:map":
            value: Any = self._mapping(node, key_path)
        elif isinstance(node, SequenceNode) and node.tag == "tag:yaml.org,2002:seq":
            value = []
            for index, item in enumerate(node.value):
                self.lines[(*key_path, index)] = item.start_mark.line + 1
                value.append(self.build(item, (*key_path, index)))
        else:  # scalars and explicitly tagged nodes: PyYAML's safe constructors
            value = self.construct_object(node, deep=True)
        self._built[id(node)] = value
        return value

    def _mapping(self, node: MappingNode, key_path: KeyPath) -> dict[str, Any]:
        first: dict[str, int] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            if not isinstance(key_node, ScalarNode):
                raise self.fail(key_node, key_path, "a key must be a plain name")
            key, line = str(key_node.value), key_node.start_mark.line + 1
            if key in first:
                raise self.fail(
                    key_node, (*key_path, key), f"duplicate key; first defined on line {first[key]}"
                )
            first[key] = line
        self.flatten_mapping(node)  # merged pairs first, so the mapping's own keys win
        result: dict[str, Any] = {}
        for key_node, value_node in node.value:
            key = str(key_node.value)
            self.lines[(*key_path, key)] = key_node.start_mark.line + 1
            result[key] = self.build(value_node, (*key_path, key))
        return result


_LineLoader.add_implicit_resolver(  # YAML 1.2 floats with an exponent and no dot: 1e-3, 5E+2
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
    list("-+0123456789"),
)


def _syntax_error(name: str, exc: yaml.YAMLError) -> ConfigError:
    """``file:line: YAML syntax error: problem``."""
    if not isinstance(exc, yaml.MarkedYAMLError):
        return ConfigError(_one_line(f"{name}: YAML syntax error: {exc}"))
    mark = exc.problem_mark or exc.context_mark
    problem = exc.problem or exc.context or "invalid YAML"
    if exc.context and exc.problem and exc.problem.startswith("but "):
        problem = f"{exc.context} {exc.problem}"  # "expected X but found Y"
    where = f"{name}:{mark.line + 1}" if mark is not None else name
    return ConfigError(_one_line(f"{where}: YAML syntax error: {problem}"))


def load_yaml(path: str | Path, *, mapping: bool = False) -> tuple[Any, ConfigSource]:
    """Read a YAML file into plain data and the line of each of its keys.

    Args:
        path: the file, shown in messages exactly as given.
        mapping: the top level must be a non-empty mapping of keys.

    Returns:
        ``(data, source)``; ``data`` is ``None`` for an empty file (unless ``mapping``).

    Raises:
        ConfigError: missing or unreadable file, invalid YAML (syntax, several documents,
            unknown tag), duplicate key, recursive or exploding aliases, or (``mapping``) an
            empty file or another top level.
    """
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{name}: is a directory, not a YAML file") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{name}: not a UTF-8 text file ({exc.reason})") from None
    except OSError as exc:
        raise ConfigError(f"{name}: cannot read: {exc.strerror or exc}") from None
    loader = _LineLoader(text, name)
    try:
        root = loader.get_single_node()
        data = None
        if root is not None:
            loader.lines[()] = root.start_mark.line + 1
            if loader.size(root) > MAX_EXPANDED_VALUES:
                raise loader.fail(
                    root, (), f"its aliases expand to more than {MAX_EXPANDED_VALUES} values"
                )
            data = loader.build(root, ())
    except yaml.YAMLError as exc:
        raise _syntax_error(name, exc) from None
    finally:
        loader.dispose()
    source = ConfigSource(Path(path), loader.lines)
    if mapping and data is None:
        raise source.error((), "the file is empty; expected a mapping of keys at top level")
    if mapping and not isinstance(data, dict):
        kind = "a list" if isinstance(data, list) else f"the value {data!r}"[:60]
        if isinstance(data, str):
            kind = f"the text {data!r}" if len(data) <= 40 else "a text"
        raise source.error(
            (), f"expected a mapping of keys at top level (key: value lines), got {kind}"
        )
    return data, source
