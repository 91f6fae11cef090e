"""Field types shared by the configuration schemas.

Scalars are *strict*: YAML already gives numbers, booleans and strings their types, so a value of
the wrong kind (``period: fast``, ``kp: "800"``, ``substeps: 1.5``, ``robot: no``) is a mistake
to report rather than something to coerce. Integers are accepted where a float is expected.
Floats must be finite. Constraints are attached with ``annotated_types`` so that
:mod:`wbc.config.validation` can state them in messages ("expected a number > 0").

:class:`KeyDiscriminator` selects the member of a tagged union of models (``controller: {type:
joint_pd, ...}``) from a key of the mapping, with an optional default when the key is absent.

:class:`Record` is the base of every section of a configuration file: frozen, unknown keys
rejected.
"""

from __future__ import annotations

from typing import Annotated, Any

from annotated_types import Ge, Gt, MinLen
from pydantic import BaseModel, ConfigDict, Field, Strict

__all__ = [
    "Bool",
    "Float",
    "KeyDiscriminator",
    "Name",
    "NonNegativeFloat",
    "NonNegativeInt",
    "PositiveFloat",
    "PositiveInt",
    "Record",
    "Vector3",
]

Float = Annotated[float, Strict(), Field(allow_inf_nan=False)]
"""A finite number (an integer is accepted)."""

PositiveFloat = Annotated[float, Strict(), Field(allow_inf_nan=False), Gt(0)]
"""A finite number > 0."""

NonNegativeFloat = Annotated[float, Strict(), Field(allow_inf_nan=False), Ge(0)]
"""A finite number >= 0."""

PositiveInt = Annotated[int, Strict(), Ge(1)]
"""An integer >= 1."""

NonNegativeInt = Annotated[int, Strict(), Ge(0)]
"""An integer >= 0."""

Bool = Annotated[bool, Strict()]
"""``true`` or ``false``."""

Name = Annotated[str, Strict(), MinLen(1)]
"""A non-empty string."""

Vector3 = tuple[Float, Float, Float]
"""Three finite numbers, written as a YAML list ``[x, y, z]``."""


class Record(BaseModel):
    """Base of every section of a configuration file: frozen, unknown keys rejected."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class KeyDiscriminator:
    """Pick the member of a tagged union from one key of the input mapping.

    Use with :class:`pydantic.Discriminator` and members annotated with :class:`pydantic.Tag`::

        ControllerConfig = Annotated[
            Annotated[JointPdConfig, Tag("joint_pd")] | Annotated[QpConfig, Tag("wbc_qp")],
            Discriminator(KeyDiscriminator("type", default="joint_pd")),
        ]

    Unlike ``Field(discriminator="type")`` the key may be omitted when a default is given, and
    :mod:`wbc.config.validation` reads :attr:`key` to point its messages at that key.

    Attributes:
        key: the mapping key holding the tag.
        default: the tag used when the key is absent; ``None`` makes the key required.
    """

    def __init__(self, key: str = "type", *, default: str | None = None) -> None:
        """Create the discriminator.

        Args:
            key: the mapping key holding the tag.
            default: the tag used when the key is absent; ``None`` makes the key required.
        """
        self.key = key
        self.default = default
        self.__name__ = key  # pydantic names the discriminator in its own messages

    def __call__(self, value: Any) -> Any:
        """Return the tag of a raw mapping or of an already built model, or ``None``."""
        if isinstance(value, dict):
            return value.get(self.key, self.default)
        return getattr(value, self.key, None)

    def __repr__(self) -> str:
        """Show the key and default."""
        return f"KeyDiscriminator({self.key!r}, default={self.default!r})"
