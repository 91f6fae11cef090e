"""YAML loading that remembers the line of every key.

:func:`load_yaml` reads a file with a :class:`yaml.SafeLoader` subclass into plain data (dicts,
lists, scalars) and a :class:`ConfigSource`: the path and the 1-based line of every mapping key
and list item, by key path (``("pushes", 0, "body")``), so that any later stage can report a
mistake as ``tasks/stand.yaml:12: pushes[0].forse: unknown key; ...`` with
:meth:`ConfigSource.error`. Beyond PyYAML's safe loader it rejects a key written twice in one
mapping, keeps keys as written (``on:`` stays the string ``"on"``), reads YAML 1.2 floats
(``1e-3``) as numbers, and cannot be made to hang or crash: it reads at most
:data:`MAX_FILE_BYTES`, refuses aliases that expand to more than :data:`MAX_EXPANDED_VALUES`
values (a few hundred bytes can otherwise expand to billions) and nesting deeper than
:data:`MAX_NESTING_DEPTH` (aliases expanded), and reports in one located line what PyYAML would
raise as a traceback or read silently as something else: control characters (NUL, BEL, ESC, ...),
YAML 1.1 base-60 and leading-zero octal numbers (``duration: 1:00`` is 60, ``substeps: 010``
is 8), and scalars its constructors cannot convert (``!!int abc``, a 5,000-digit integer).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml
from yaml.events import MappingStartEvent, SequenceStartEvent
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from wbc.exceptions import ConfigError

__all__ = [
    "MAX_EXPANDED_VALUES",
    "MAX_FILE_BYTES",
    "MAX_NESTING_DEPTH",
    "ConfigSource",
    "KeyPath",
    "format_key_path",
    "load_yaml",
]

KeyPath = tuple[str | int, ...]
"""Location of a value in a document: mapping keys (``str``) and list indices (``int``)."""

MAX_EXPANDED_VALUES = 10_000
"""Most values (scalars, lists and mappings) a document may hold once its aliases are expanded.
The largest shipped scenario holds about 300; PyYAML's pure-Python reader takes 20-40 µs a
value, so 10,000 values read in well under a second where the earlier cap of 100,000 took 2-4 s
(and a 600-byte alias bomb expands to billions)."""

MAX_NESTING_DEPTH = 32
"""Most levels of lists and mappings inside each other, aliases expanded. The deepest value of a
scenario is 5 levels down (``controller.constraints.contact_wrench_cone.mu``); 32 leaves room for
any schema while keeping the recursion of PyYAML's composer, of this loader, of pydantic and of
the message renderer far below Python's limit (1,000 frames: 1,000 nested brackets overflowed
it)."""

MAX_FILE_BYTES = 1_000_000
"""Largest file read [bytes]. The largest shipped scenario is a few kilobytes; the cap bounds the
time and memory of reading (``wbc validate /dev/zero`` would otherwise never end)."""

_CONTROL_NAMES = (
    *("NUL", "SOH", "STX", "ETX", "EOT", "ENQ", "ACK", "BEL", "BS", "HT", "LF", "VT"),
    *("FF", "CR", "SO", "SI", "DLE", "DC1", "DC2", "DC3", "DC4", "NAK", "SYN", "ETB"),
    *("CAN", "EM", "SUB", "ESC", "FS", "GS", "RS", "US"),
)  # the C0 control characters' abbreviations, U+0000 to U+001F
_CONTROL_IN_VALUE = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x9f]")  # "\e" etc.
_SEXAGESIMAL = re.compile(r"^[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?$")
_OCTAL = re.compile(r"^[-+]?0[0-7_]+$")
_INT_TAG, _FLOAT_TAG = "tag:yaml.org,2002:int", "tag:yaml.org,2002:float"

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


def _character_name(char: str) -> str:
    """``U+001B (ESC)``; ``U+FFFE`` for a character without a short name."""
    code = ord(char)
    if code < len(_CONTROL_NAMES):
        return f"U+{code:04X} ({_CONTROL_NAMES[code]})"
    if code == 0x7F:
        return "U+007F (DEL)"
    return f"U+{code:04X}"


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
        self._sizes: dict[int, tuple[int, int]] = {}  # node id -> (values, depth), aliases expanded
        self._depth = 0  # lists and mappings around the node being composed
        self._composed = 0  # nodes composed so far (aliases not expanded)

    def compose_node(self, parent: Node | None, index: object) -> Node:
        """PyYAML's composer (recursive), stopping beyond :data:`MAX_NESTING_DEPTH` levels of
        lists and mappings or :data:`MAX_EXPANDED_VALUES` nodes."""
        collection = self.check_event(SequenceStartEvent, MappingStartEvent)
        self._depth += collection
        self._composed += 1
        try:
            message = None
            if self._depth > MAX_NESTING_DEPTH:
                message = f"lists and mappings nested more than {MAX_NESTING_DEPTH} levels deep"
            elif self._composed > MAX_EXPANDED_VALUES:
                message = f"holds more than {MAX_EXPANDED_VALUES} values"
            if message is not None:
                line = self.peek_event().start_mark.line + 1
                raise ConfigSource(Path(self.name), {(): line}).error((), message)
            return super().compose_node(parent, index)  # type: ignore[no-any-return]
        finally:
            self._depth -= collection

    def fail(self, node: Node, key_path: KeyPath, message: str) -> ConfigError:
        return ConfigSource(Path(self.name), {key_path: node.start_mark.line + 1}).error(
            key_path, message
        )

    def size(self, node: Node, active: frozenset[int] = frozenset()) -> tuple[int, int]:
        """``(values, levels of lists and mappings)`` of ``node``, aliases expanded (memoised);
        a scalar is ``(1, 0)``. A cycle, too many values or too deep a nesting is an error at
        the first node (in document order) that has it.

        The recursion follows the composed tree (at most :data:`MAX_NESTING_DEPTH` deep): an
        alias comes after its anchor in the document, so its node is already memoised.
        """
        if id(node) in active:
            raise self.fail(node, (), "recursive YAML alias")
        if id(node) not in self._sizes:
            inner = active | {id(node)}
            children: list[Node] = []
            if isinstance(node, MappingNode):
                children = [child for pair in node.value for child in pair]
            elif isinstance(node, SequenceNode):
                children = list(node.value)
            values, depth = 1, 0
            for child in children:
                child_values, child_depth = self.size(child, inner)
                values, depth = values + child_values, max(depth, child_depth)
            depth += isinstance(node, MappingNode | SequenceNode)
            if values > MAX_EXPANDED_VALUES:  # the smallest node too big: where aliases pile up
                raise self.fail(
                    node,
                    (),
                    f"holds more than {MAX_EXPANDED_VALUES} values once its aliases are expanded",
                )
            if depth > MAX_NESTING_DEPTH:
                raise self.fail(
                    node,
                    (),
                    f"its aliases expand to lists and mappings nested more than "
                    f"{MAX_NESTING_DEPTH} levels deep",
                )
            self._sizes[id(node)] = (values, depth)
        return self._sizes[id(node)]

    def scalar(self, node: ScalarNode, key_path: KeyPath) -> Any:
        """The value of a scalar: PyYAML's safe constructors, refusing YAML 1.1's surprises."""
        text = str(node.value)
        if node.tag in (_INT_TAG, _FLOAT_TAG) and node.style is None:
            kind = "base-60 (sexagesimal)" if _SEXAGESIMAL.match(text) else None
            if kind is None and node.tag == _INT_TAG and _OCTAL.match(text):
                kind = "octal"
            if kind is not None:
                try:
                    read = f", read as {self.construct_object(node, deep=True)!r}"
                except ValueError:  # more digits than Python converts
                    read = ""
                shown = text if len(text) <= 40 else text[:40] + "..."
                raise self.fail(
                    node,
                    key_path,
                    f"{shown} is a YAML 1.1 {kind} number{read}; write the number you mean in "
                    f"decimal, or quote it ('{shown}') for a text",
                )
        try:
            value = self.construct_object(node, deep=True)
        except yaml.YAMLError:
            raise  # an unknown tag: reported as PyYAML words it
        except Exception:  # PyYAML's constructors raise anything on bad text (KeyError, ...)
            shown = repr(text[:40]) + ("..." if len(text) > 40 else "")
            tag = str(node.tag).replace("tag:yaml.org,2002:", "!!")
            long = tag == "!!int" and len(text) > 40  # Python reads at most 4,300 digits
            digits = f" (an integer of {len(text)} characters)" if long else ""
            raise self.fail(node, key_path, f"cannot read {shown} as {tag}{digits}") from None
        if isinstance(value, int) and value.bit_length() > 63:  # 0xfff...: no setting's size
            shown = repr(text[:40]) + ("..." if len(text) > 40 else "")
            raise self.fail(node, key_path, f"{shown} is an integer of more than 64 bits")
        if isinstance(value, str):
            self.check_text(node, key_path, value)
        return value

    def check_text(self, node: Node, key_path: KeyPath, text: str, what: str = "text") -> None:
        """Refuse a control character written as an escape (``"\\e"``) in a key or value."""
        found = _CONTROL_IN_VALUE.search(text)
        if found is not None:
            raise self.fail(
                node,
                key_path,
                f"control character {_character_name(found.group())} in a {what}; remove it",
            )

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
        elif isinstance(node, ScalarNode):
            value = self.scalar(node, key_path)
        else:  # explicitly tagged collections (!!set, !!omap): PyYAML's safe constructors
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
            self.check_text(key_node, key_path, key, what="key")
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
    if exc.context and "duplicate anchor" in exc.context and exc.context_mark is not None:
        anchor = exc.context.split(";")[0]  # "found duplicate anchor 'x'; first occurrence"
        problem = f"{anchor} (first defined on line {exc.context_mark.line + 1})"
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
        with Path(path).open("rb") as stream:
            raw = stream.read(MAX_FILE_BYTES + 1)
        if len(raw) > MAX_FILE_BYTES:
            raise ConfigError(
                f"{name}: larger than {MAX_FILE_BYTES} bytes; a scenario is a few kilobytes"
            )
        text = raw.decode("utf-8")
    except FileNotFoundError:
        raise ConfigError(f"{name}: no such file") from None
    except IsADirectoryError:
        raise ConfigError(f"{name}: is a directory, not a YAML file") from None
    except UnicodeDecodeError as exc:
        raise ConfigError(f"{name}: not a UTF-8 text file ({exc.reason})") from None
    except OSError as exc:
        raise ConfigError(f"{name}: cannot read: {exc.strerror or exc}") from None
    bad = yaml.reader.Reader.NON_PRINTABLE.search(text)
    if bad is not None:
        line = text.count("\n", 0, bad.start()) + 1
        column = bad.start() - (text.rfind("\n", 0, bad.start()) + 1) + 1
        raise ConfigError(
            f"{name}:{line}: control character {_character_name(bad.group())} at column "
            f"{column}; YAML allows only tabs, line breaks and printable characters"
        )
    loader = _LineLoader(text, name)
    try:
        root = loader.get_single_node()
        data = None
        if root is not None:
            loader.lines[()] = root.start_mark.line + 1
            loader.size(root)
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
