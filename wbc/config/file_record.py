"""What a top-level YAML file record (a scenario, a campaign) does beside its own fields.

* its ``name`` defaults to the file's stem;
* its ``robot`` is checked against the validation context's ``robots``, when given;
* it remembers the file it was read from (:attr:`FileRecord.source`: for messages, and for
  paths relative to the file).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, ClassVar

from pydantic import PrivateAttr, ValidationInfo, field_validator, model_validator

from wbc.config.fields import Record, config_value_error
from wbc.config.yaml_source import ConfigSource

__all__ = ["FileRecord"]


class FileRecord(Record):
    """Base of the records read from a whole file; subclasses have ``name`` and ``robot``.

    Attributes:
        kind: the word for the record in a placeholder source, ``<scenario NAME>``.
    """

    kind: ClassVar[str] = "file"
    _source: ConfigSource | None = PrivateAttr(default=None)

    @property
    def source(self) -> ConfigSource:
        """The file this record was read from (``<KIND NAME>`` if built in code)."""
        name = getattr(self, "name", "")
        return self._source or ConfigSource(Path(f"<{self.kind} {name}>"), {})

    @model_validator(mode="before")
    @classmethod
    def _default_name(cls, data: Any, info: ValidationInfo) -> Any:
        """Use the file stem as the name when the file gives none."""
        source = (info.context or {}).get("source")
        if isinstance(data, dict) and "name" not in data and isinstance(source, ConfigSource):
            return {"name": source.path.stem, **data}
        return data

    @field_validator("robot", check_fields=False)
    @classmethod
    def _check_robot(cls, value: str, info: ValidationInfo) -> str:
        """Accept only the context's ``robots`` when given."""
        robots = (info.context or {}).get("robots")
        if robots is not None and value not in robots:
            raise config_value_error(f"{value!r} is not a robot", allowed=robots)
        return value

    @model_validator(mode="after")
    def _attach_source(self, info: ValidationInfo) -> Any:
        """Remember the source file of the validation context."""
        source = (info.context or {}).get("source")
        if isinstance(source, ConfigSource):
            self._source = source
        return self
