"""Output folders that lose nothing: what a run may write, and where.

A run writes only into a folder it has *claimed* (:meth:`OutputFolder.claim` for ``--out DIR``,
:meth:`OutputFolder.fresh` for the default ``runs/<name>-<time>``), and it never deletes or
overwrites a file it did not create:

* every file a run creates is listed in the folder's manifest, ``wbc-run.json``, *before* the
  file is created (so an interrupted run still lists it), and is opened exclusively (``"x"``:
  an existing file of the same name is never truncated);
* a claimed folder must be empty or absent; one that holds files is refused in one line
  (:class:`OutputFolderError`, a :class:`~wbc.exceptions.ConfigError`: exit status 2);
* with ``overwrite=True`` (``wbc run --overwrite``) a folder that holds files is accepted only
  when it has a valid manifest (it was a wbc run's folder) and every file the new run may write
  is either absent or listed there; when the run begins, the files the *old manifest lists* are
  removed (its figures too, if the new run draws none) and nothing else is touched;
* every problem with the folder (inside a file, equal to a file, not creatable, not writable, not
  a wbc run's folder) is found by :meth:`~OutputFolder.claim`, which the CLI calls before the
  robot is loaded; folders the claim created are removed again by :meth:`~OutputFolder.abandon`
  if the run ends before writing anything.

Default folders never collide: ``runs/<safe name>-<YYYYmmdd-HHMMSS>[-k]`` is created with an
exclusive ``mkdir`` (the first free ``k``), the name sanitised by :func:`safe_name`.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Iterable, Sequence
from datetime import datetime
from pathlib import Path
from typing import IO, Any

from wbc.exceptions import ConfigError

__all__ = [
    "MANIFEST",
    "MAX_NAME_CHARS",
    "OutputFolder",
    "OutputFolderError",
    "safe_name",
]

#: The manifest a run writes into its folder: the files it created.
MANIFEST = "wbc-run.json"
#: Longest sanitised scenario name used in a folder name [characters].
MAX_NAME_CHARS = 64
_MANIFEST_KIND = "wbc run manifest"
_MANIFEST_VERSION = 1
_UNSAFE = re.compile(r"[^A-Za-z0-9._-]+")
_MAX_LISTED = 5  # files named in a refusal


class OutputFolderError(ConfigError):
    """An output folder that cannot be used as it is (one line: the folder and why)."""


def safe_name(name: str, max_chars: int = MAX_NAME_CHARS) -> str:
    """``name`` as one safe path component: ``[A-Za-z0-9._-]`` only, no leading ``.``/``-``.

    Runs of other characters (path separators, spaces, control characters, non-ASCII) become
    one ``_``; ``../../x`` becomes ``x``, ``/etc/passwd`` ``etc_passwd``; at most ``max_chars``
    characters; ``scenario`` when nothing is left.
    """
    text = _UNSAFE.sub("_", name).lstrip("._-")
    text = text[:max_chars].rstrip("._-")
    return text or "scenario"


def _plain(name: Any) -> bool:
    """A file name of this folder itself (no separator, not ``.``/``..``, not the manifest)."""
    return (
        isinstance(name, str)
        and name not in ("", ".", "..", MANIFEST)
        and "/" not in name
        and "\\" not in name
        and "\0" not in name
    )


def _listing(names: Iterable[str]) -> str:
    names = sorted(names)
    shown = ", ".join(names[:_MAX_LISTED])
    return shown + (f", ... ({len(names)} in all)" if len(names) > _MAX_LISTED else "")


def _reason(error: OSError) -> str:
    return error.strerror or type(error).__name__


class OutputFolder:
    """A claimed output folder (use :meth:`claim` or :meth:`fresh`).

    Attributes:
        path: the folder, as given (or as built for a default folder).
        created: files this run created here, in order (the manifest's ``files``).
        stale: files of an earlier wbc run that :meth:`begin` removes (``overwrite``).
    """

    def __init__(self, path: Path, *, stale: Sequence[str] = (), made: Sequence[Path] = ()):
        self.path = path
        self.created: list[str] = []
        self.stale: tuple[str, ...] = tuple(stale)
        self._made = list(made)  # folders this claim created, outermost first
        self._begun = False
        self._meta: dict[str, Any] = {}
        self._status = "running"

    @property
    def made_here(self) -> bool:
        """The claim created the folder itself (it did not exist)."""
        return bool(self._made) and self._made[-1] == self.path

    # --- claiming ---------------------------------------------------------------------------

    @classmethod
    def claim(
        cls, path: str | Path, *, overwrite: bool = False, names: Iterable[str] = ()
    ) -> OutputFolder:
        """Check ``path`` can take a run that writes ``names`` (and the manifest); create it.

        Args:
            path: the folder (``--out``).
            overwrite: accept a folder of an earlier wbc run (see the module docstring).
            names: every file name the run may write there (plain names).

        Raises:
            OutputFolderError: ``--out DIR: <why>``: inside a file, a file, not creatable, not
                writable, holds files (without ``overwrite``), not a wbc run's folder, or holds
                a file of a name the run writes that its manifest does not list.
        """
        path = Path(path)
        label = f"--out {path}"
        names = tuple(names)
        for name in names:
            if not _plain(name):
                raise ValueError(f"not a plain file name: {name!r}")
        try:
            made = _make_folder(path, label)
            try:
                existing = sorted(os.listdir(path))
                stale = cls._check_contents(path, label, existing, overwrite, names)
                _probe_writable(path, label)
            except BaseException:
                _remove_empty(made)
                raise
        except (OSError, ValueError) as error:  # ENAMETOOLONG, a NUL in the path, ...
            why = _reason(error) if isinstance(error, OSError) else str(error)
            raise OutputFolderError(f"{label}: cannot be used: {why}") from None
        return cls(path, stale=stale, made=made)

    @classmethod
    def fresh(cls, name: str, root: str | Path = "runs") -> OutputFolder:
        """A new folder ``root/<safe_name(name)>-<YYYYmmdd-HHMMSS>[-k]``, never an existing one.

        Raises:
            OutputFolderError: ``root`` is a file or inside one, or cannot be created/written.
        """
        root = Path(root)
        label = f"output folder {root}"
        stem = f"{safe_name(name)}-{datetime.now().strftime('%Y%m%d-%H%M%S')}"
        try:
            made = _make_folder(root, label)
            try:
                for k in range(1, 10_000):
                    path = root / (stem if k == 1 else f"{stem}-{k}")
                    try:
                        path.mkdir()
                    except FileExistsError:
                        continue
                    break
                else:
                    raise OutputFolderError(f"{label}: no free folder name for {stem}")
                made.append(path)
                _probe_writable(path, f"output folder {path}")
            except BaseException:
                _remove_empty(made)
                raise
        except OSError as error:
            raise OutputFolderError(f"{label}: cannot be used: {_reason(error)}") from None
        return cls(path, made=made)

    @staticmethod
    def _check_contents(
        path: Path, label: str, existing: list[str], overwrite: bool, names: tuple[str, ...]
    ) -> tuple[str, ...]:
        """The old run's files to remove (overwrite); raise if the folder may not be used."""
        if not existing:
            return ()
        if not overwrite:
            raise OutputFolderError(
                f"{label}: the folder holds {len(existing)} file(s) ({_listing(existing)}); a "
                "run never replaces files: give a new folder, or --overwrite to replace the "
                "files of an earlier wbc run there"
            )
        if MANIFEST not in existing:
            raise OutputFolderError(
                f"{label}: not the folder of a wbc run (no {MANIFEST}), so --overwrite replaces "
                f"nothing in it ({_listing(existing)})"
            )
        listed = _read_manifest(path / MANIFEST, label)
        for name in names:
            target = path / name
            if name in listed:
                if target.is_dir() and not target.is_symlink():
                    raise OutputFolderError(f"{label}: {name} is a folder; nothing replaced")
            elif os.path.lexists(target):
                raise OutputFolderError(
                    f"{label}: {name} was not written by the wbc run there (not in its "
                    f"{MANIFEST}); nothing replaced"
                )
        return tuple(n for n in listed if os.path.lexists(path / n))

    # --- writing ----------------------------------------------------------------------------

    def begin(self, **meta: Any) -> None:
        """Start writing: remove the old run's listed files (``overwrite``), write the manifest.

        Args:
            meta: JSON-serialisable facts stored in the manifest (scenario, robot, ...).
        """
        if self._begun:
            if meta:  # begun by an earlier file (the settling's log): add the run's facts
                self._meta.update(meta)
                self._write_manifest(self._status)
            return
        for name in self.stale:
            target = self.path / name
            if target.is_symlink() or target.is_file():
                target.unlink()
        self.stale = ()
        self._meta = {"started": datetime.now().isoformat(timespec="seconds"), **meta}
        self._begun = True
        self._made = []  # from now on the folder holds this run's files: never removed
        self._write_manifest("running")

    def new_path(self, name: str) -> Path:
        """Register ``name`` in the manifest and create it empty (exclusively); its path.

        Raises:
            OutputFolderError: a file of that name exists (never replaced).
        """
        if not _plain(name):
            raise ValueError(f"not a plain file name: {name!r}")
        self.begin()
        if name not in self.created:
            self.created.append(name)
            self._write_manifest(self._status)
        target = self.path / name
        try:
            with target.open("x"):
                pass
        except FileExistsError:
            raise OutputFolderError(
                f"output folder {self.path}: {name} exists and was not created by this run; "
                "it is left as it is"
            ) from None
        return target

    def open(self, name: str, **kwargs: Any) -> IO[Any]:
        """:meth:`new_path`, then the file opened for writing (``kwargs`` to :func:`open`)."""
        return self.new_path(name).open("w", **kwargs)

    def finish(self, status: str) -> None:
        """Record how the run ended (``finished``, ``interrupted``, ``failed``, ...)."""
        if self._begun:
            self._write_manifest(status)

    def abandon(self) -> None:
        """The run ended before writing anything: remove the folders the claim created."""
        if not self._begun:
            _remove_empty(self._made)
            self._made = []

    @staticmethod
    def mark(path: Path, status: str) -> None:
        """Set the status in the manifest of the run folder ``path`` (another process's run),
        if it has a valid one."""
        manifest = path / MANIFEST
        try:
            record = json.loads(manifest.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return
        if not isinstance(record, dict) or record.get("kind") != _MANIFEST_KIND:
            return
        record["status"] = status
        tmp = path / f".{MANIFEST}.{os.getpid()}.tmp"
        with tmp.open("x", encoding="utf-8") as file:
            json.dump(record, file, indent=1)
            file.write("\n")
        os.replace(tmp, manifest)

    def _write_manifest(self, status: str) -> None:
        self._status = status
        record = {
            "kind": _MANIFEST_KIND,
            "version": _MANIFEST_VERSION,
            **self._meta,
            "status": status,
            "files": self.created,
        }
        tmp = self.path / f".{MANIFEST}.{os.getpid()}.tmp"
        with tmp.open("x", encoding="utf-8") as file:
            json.dump(record, file, indent=1)
            file.write("\n")
        os.replace(tmp, self.path / MANIFEST)


def _read_manifest(path: Path, label: str) -> tuple[str, ...]:
    """The files a manifest lists; raise unless it is one of ours."""
    try:
        record = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, UnicodeDecodeError, ValueError):
        record = None
    files = record.get("files") if isinstance(record, dict) else None
    if (
        not isinstance(record, dict)
        or record.get("kind") != _MANIFEST_KIND
        or not isinstance(files, list)
        or not all(_plain(name) for name in files)
    ):
        raise OutputFolderError(
            f"{label}: {MANIFEST} is not a wbc run manifest, so --overwrite replaces nothing"
        )
    return tuple(files)


def _make_folder(path: Path, label: str) -> list[Path]:
    """Create ``path`` and missing parents; the folders created, outermost first."""
    missing: list[Path] = []
    probe = path
    while not os.path.lexists(probe):
        missing.append(probe)
        if probe.parent == probe:
            break
        probe = probe.parent
    if os.path.lexists(probe) and not probe.is_dir():
        where = "is a file" if probe == path else f"is inside a file ({probe} is a file)"
        raise OutputFolderError(f"{label}: {where}")
    made: list[Path] = []
    try:
        for folder in reversed(missing):
            folder.mkdir()
            made.append(folder)
    except OSError as error:
        _remove_empty(made)
        raise OutputFolderError(f"{label}: cannot be created: {_reason(error)}") from None
    return made


def _probe_writable(path: Path, label: str) -> None:
    """Create and remove a file of our own in ``path``."""
    probe = path / f".wbc-probe-{os.getpid()}"
    try:
        with probe.open("x"):
            pass
    except OSError as error:
        raise OutputFolderError(f"{label}: not writable: {_reason(error)}") from None
    probe.unlink()


def _remove_empty(folders: Sequence[Path]) -> None:
    """Remove the folders a claim created (innermost first), each only if still empty."""
    for folder in reversed(folders):
        try:
            folder.rmdir()
        except OSError:
            return
