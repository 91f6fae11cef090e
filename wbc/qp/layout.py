"""VariableLayout: named, contiguous slices of a QP's decision vector.

The whole-body QP's decision vector is

.. math:: x = [\\dot v \\;(n_v),\\; \\tau \\;(n_j),\\; w_0 \\;(6),\\; w_1 \\;(6)]

with :math:`w_i` the contact wrench of foot i (force, moment about the sole origin, world axes).
Its size never changes across contact phases: a swing foot keeps its wrench block (the
strategies take it out of the dynamics and the tasks, and a regularisation holds it at zero).
Every task and constraint addresses the vector only through a layout, so a block can be
added (a slack, a third contact) without touching them.
"""

from __future__ import annotations

from collections.abc import Sequence

from wbc.exceptions import WbcError

__all__ = ["VariableLayout"]


class VariableLayout:
    """Named slices of the decision vector, in the order given.

    Args:
        blocks: (name, size) pairs; names unique, sizes > 0.
    """

    def __init__(self, blocks: Sequence[tuple[str, int]]) -> None:
        self._slices: dict[str, slice] = {}
        start = 0
        for name, size in blocks:
            if name in self._slices:
                raise WbcError(f"variable block {name!r} appears twice")
            if size <= 0:
                raise WbcError(f"variable block {name!r} has size {size}; sizes must be > 0")
            self._slices[name] = slice(start, start + size)
            start += size
        self.size = start

    @classmethod
    def inverse_dynamics(cls, nv: int, nj: int, n_feet: int = 2) -> VariableLayout:
        """The whole-body layout: ``dv`` (nv), ``tau`` (nj), ``w0`` … ``w{n-1}`` (6 each)."""
        return cls([("dv", nv), ("tau", nj), *[(f"w{i}", 6) for i in range(n_feet)]])

    @property
    def names(self) -> tuple[str, ...]:
        """Block names in order."""
        return tuple(self._slices)

    def __contains__(self, name: object) -> bool:
        return name in self._slices

    def slice(self, name: str) -> slice:
        """The slice of block ``name``."""
        try:
            return self._slices[name]
        except KeyError:
            raise WbcError(
                f"variable block {name!r} not in the layout; blocks are: {', '.join(self._slices)}"
            ) from None

    def wrench(self, foot: int) -> slice:
        """The slice of foot ``foot``'s contact wrench."""
        return self.slice(f"w{foot}")

    def __repr__(self) -> str:
        parts = ", ".join(f"{n}[{s.start}:{s.stop}]" for n, s in self._slices.items())
        return f"VariableLayout({parts})"
