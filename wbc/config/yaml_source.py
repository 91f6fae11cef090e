"""YAML loading that remembers where every key came from.

:func:`load_yaml` reads a file with a :class:`yaml.SafeLoader` subclass and returns plain Python
data (dicts, lists, scalars) together with a :class:`ConfigSource`: the file's path and the
1-based line of every mapping key and sequence item, indexed by key path (a tuple of ``str`` keys
and ``int`` indices, e.g. ``("pushes", 0, "body")``). Every later stage that finds a mistake in
the data turns it into a one-line :class:`~wbc.exceptions.ConfigError` with
:meth:`ConfigSource.error`::

    tasks/stand.yaml:12: pushes[0].forse: unknown key; allowed keys: body, point, force

Beyond plain PyYAML, the loader

- rejects a key written twice in one mapping (PyYAML silently keeps the last one),
- keeps mapping keys as the text the user wrote (``on:``, ``yes:`` or ``1:`` stay strings
  instead of becoming ``True`` or ``1``),
- reads YAML 1.2 floats such as ``1e-3`` as numbers (YAML 1.1 wants ``1.0e-3``).
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from wbc.exceptions import ConfigError

__all__ = ["ConfigSource", "KeyPath", "format_key_path", "load_yaml", "load_yaml_mapping"]

KeyPath = tuple[str | int, ...]
"""Location of a value inside a document: mapping keys (``str``) and list indices (``int``)."""

_PLAIN_KEY = re.compile(r"^[A-Za-z_][A-Za-z0-9_-]*$")
_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"
_MERGE_TAG = "tag:yaml.org,2002:merge"
_MAX_ALLOWED_SHOWN = 40


def format_key_path(key_path: KeyPath) -> str:
    """Render a key path the way a user reads it in the YAML file.

    Args:
        key_path: keys and indices from the document root, e.g. ``("pushes", 0, "body")``.

    Returns:
        The dotted form, e.g. ``"pushes[0].body"``; ``""`` for the root. Keys that are not plain
        names are quoted in brackets (``stack['my key']``).
    """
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
    """Collapse line breaks (and the indentation around them) into single spaces."""
    return re.sub(r"\s*[\r\n]+\s*", " ", text).strip()


@dataclass(frozen=True)
class ConfigSource:
    """Where a configuration document came from, and the line of each of its keys.

    Attributes:
        path: the file as the user named it (shown verbatim in messages).
        lines: 1-based line of every mapping key and sequence item, by key path; the root ``()``
            maps to the line where the top-level node starts.
    """

    path: Path
    lines: Mapping[KeyPath, int] = field(default_factory=dict, hash=False, compare=False)

    def __post_init__(self) -> None:
        """Freeze the line table so the record is immutable all the way down."""
        object.__setattr__(self, "lines", MappingProxyType(dict(self.lines)))

    def line_of(self, key_path: KeyPath) -> int | None:
        """Line of a key path, or of its nearest ancestor that has one.

        Args:
            key_path: keys and indices from the document root.

        Returns:
            The 1-based line, or ``None`` when neither the path nor any ancestor is known (e.g. a
            source built in code rather than read from a file).
        """
        path = tuple(key_path)
        while True:
            line = self.lines.get(path)
            if line is not None:
                return line
            if not path:
                return None
            path = path[:-1]

    def format(
        self,
        key_path: KeyPath,
        message: str,
        allowed: Iterable[object] | None = None,
        *,
        allowed_label: str = "allowed",
    ) -> str:
        """Build the one-line message ``file:line: key.path: message; allowed: a, b``.

        Args:
            key_path: where the mistake is; ``()`` for the document as a whole.
            message: what is wrong, without the location.
            allowed: the valid alternatives, listed after the message when given.
            allowed_label: the word introducing the alternatives (e.g. ``"allowed keys"``).

        Returns:
            The message, on one line.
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
        return _one_line(text)

    def error(
        self,
        key_path: KeyPath,
        message: str,
        allowed: Iterable[object] | None = None,
        *,
        allowed_label: str = "allowed",
    ) -> ConfigError:
        """Build (not raise) a :class:`ConfigError` pointing at a key of this document.

        Example::

            raise scenario.source.error(("pushes", 0, "body"), "body 'x' not found",
                                        allowed=model.body_names)

        gives ``tasks/stand.yaml:12: pushes[0].body: body 'x' not found; allowed: pelvis, ...``.

        Args:
            key_path: where the mistake is; ``()`` for the document as a whole.
            message: what is wrong, without the location.
            allowed: the valid alternatives, listed after the message when given.
            allowed_label: the word introducing the alternatives (e.g. ``"allowed keys"``).

        Returns:
            The error, for the caller to raise.
        """
        return ConfigError(self.format(key_path, message, allowed, allowed_label=allowed_label))


def _add_yaml12_floats(loader_cls: type[yaml.SafeLoader]) -> None:
    """Teach a loader class YAML 1.2 floats with an exponent and no dot (``1e-3``, ``5E+2``)."""
    loader_cls.add_implicit_resolver(
        "tag:yaml.org,2002:float",
        re.compile(r"^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$"),
        list("-+0123456789"),
    )


class _LineLoader(yaml.SafeLoader):
    """A SafeLoader that builds plain data while recording the line of every key and item.

    Construction is driven by :meth:`construct_tracked` instead of PyYAML's constructor so that
    each value is reached through its key path; scalars still go through the safe constructors.
    """

    def __init__(self, stream: str, source_name: str) -> None:
        """Prepare to load ``stream``; ``source_name`` names the file in error messages."""
        super().__init__(stream)
        self.source_name = source_name
        self.lines: dict[KeyPath, int] = {}
        self._active: set[int] = set()  # ids of nodes under construction (alias cycles)
        self._dup_checked: set[int] = set()  # mapping nodes already checked for duplicate keys

    def _fail(self, line: int, key_path: KeyPath, message: str) -> ConfigError:
        """Build a located error while the source is still being read."""
        return ConfigSource(Path(self.source_name), {key_path: line}).error(key_path, message)

    def construct_tracked(self, node: Node, key_path: KeyPath) -> Any:
        """Build the plain value of ``node`` found at ``key_path``, recording lines below it.

        Args:
            node: the composed YAML node.
            key_path: where the node sits in the document.

        Returns:
            dicts for mappings, lists for sequences, safe-constructed scalars otherwise.

        Raises:
            ConfigError: duplicate key, non-scalar key or recursive alias.
        """
        if isinstance(node, ScalarNode):
            return self.construct_object(node, deep=True)
        if id(node) in self._active:
            raise self._fail(node.start_mark.line + 1, key_path, "recursive YAML alias")
        if isinstance(node, MappingNode) and node.tag == _MAP_TAG:
            self._active.add(id(node))
            try:
                return self._construct_mapping_tracked(node, key_path)
            finally:
                self._active.discard(id(node))
        if isinstance(node, SequenceNode) and node.tag == _SEQ_TAG:
            self._active.add(id(node))
            try:
                items = []
                for index, item in enumerate(node.value):
                    self.lines[(*key_path, index)] = item.start_mark.line + 1
                    items.append(self.construct_tracked(item, (*key_path, index)))
                return items
            finally:
                self._active.discard(id(node))
        return self.construct_object(node, deep=True)  # explicitly tagged (!!set, !!omap, ...)

    def _key_text(self, key_node: Node, key_path: KeyPath) -> str:
        """The key as the user wrote it; keys must be scalars."""
        if not isinstance(key_node, ScalarNode):
            kind = "a list" if isinstance(key_node, SequenceNode) else "a mapping"
            raise self._fail(
                key_node.start_mark.line + 1, key_path, f"a key must be a plain name, got {kind}"
            )
        return str(key_node.value)

    def _construct_mapping_tracked(self, node: MappingNode, key_path: KeyPath) -> dict[str, Any]:
        """Build a mapping: check duplicates among its own keys, apply ``<<`` merges, recurse."""
        if id(node) not in self._dup_checked:
            first_line: dict[str, int] = {}
            for key_node, _ in node.value:
                if key_node.tag == _MERGE_TAG:
                    continue
                key = self._key_text(key_node, key_path)
                line = key_node.start_mark.line + 1
                if key in first_line:
                    raise self._fail(
                        line,
                        (*key_path, key),
                        f"duplicate key; first defined on line {first_line[key]}",
                    )
                first_line[key] = line
            self._dup_checked.add(id(node))
        self.flatten_mapping(node)  # merged pairs first, so the mapping's own keys win
        result: dict[str, Any] = {}
        for key_node, value_node in node.value:
            key = self._key_text(key_node, key_path)
            self.lines[(*key_path, key)] = key_node.start_mark.line + 1
            result[key] = self.construct_tracked(value_node, (*key_path, key))
        return result


_add_yaml12_floats(_LineLoader)


def _syntax_error(name: str, exc: yaml.YAMLError) -> ConfigError:
    """Turn a PyYAML exception into ``file:line: YAML syntax error: problem``."""
    if isinstance(exc, yaml.MarkedYAMLError):
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or exc.context or "invalid YAML"
        if exc.context and exc.problem and exc.problem.startswith("but "):
            problem = f"{exc.context} {exc.problem}"  # "expected X but found Y"
        where = f"{name}:{mark.line + 1}" if mark is not None else name
        return ConfigError(_one_line(f"{where}: YAML syntax error: {problem}"))
    return ConfigError(_one_line(f"{name}: YAML syntax error: {exc}"))


def load_yaml(path: str | Path) -> tuple[Any, ConfigSource]:
    """Read a YAML file into plain data and the line of each of its keys.

    Args:
        path: the file; it is shown in messages exactly as given.

    Returns:
        ``(data, source)``: the document as dicts, lists and scalars (``None`` for an empty
        file), and the :class:`ConfigSource` to report mistakes in it.

    Raises:
        ConfigError: the file is missing or unreadable, is not valid YAML (syntax, several
            documents, unknown tag), has a duplicate key or a recursive alias.
    """
    file = Path(path)
    name = str(path)
    try:
        text = file.read_text(encoding="utf-8")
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
        if root is None:
            return None, ConfigSource(file, {})
        loader.lines[()] = root.start_mark.line + 1
        data = loader.construct_tracked(root, ())
    except yaml.YAMLError as exc:
        raise _syntax_error(name, exc) from None
    finally:
        loader.dispose()
    return data, ConfigSource(file, loader.lines)


def _kind(value: object) -> str:
    """A short name for the kind of a top-level YAML value."""
    if isinstance(value, Sequence) and not isinstance(value, str):
        return "a list"
    if isinstance(value, str):
        return f"the text {value!r}" if len(value) <= 40 else "a text"
    return f"the value {value!r}"


def load_yaml_mapping(path: str | Path) -> tuple[dict[str, Any], ConfigSource]:
    """Read a YAML file whose top level must be a mapping of keys.

    Args:
        path: the file; it is shown in messages exactly as given.

    Returns:
        ``(data, source)`` as for :func:`load_yaml`, with ``data`` a dict.

    Raises:
        ConfigError: as for :func:`load_yaml`, or the file is empty or its top level is not a
            mapping.
    """
    data, source = load_yaml(path)
    if data is None:
        raise source.error((), "the file is empty; expected a mapping of keys at top level")
    if not isinstance(data, dict):
        raise source.error(
            (), f"expected a mapping of keys at top level (key: value lines), got {_kind(data)}"
        )
    return data, source
