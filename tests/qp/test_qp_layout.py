"""VariableLayout: slices in order, the whole-body layout, and errors that list the blocks."""

from __future__ import annotations

import pytest

from wbc.exceptions import WbcError
from wbc.qp.layout import VariableLayout


def test_slices_are_contiguous_in_order() -> None:
    layout = VariableLayout([("a", 3), ("b", 1), ("c", 4)])
    assert layout.size == 8
    assert layout.names == ("a", "b", "c")
    assert layout.slice("a") == slice(0, 3)
    assert layout.slice("b") == slice(3, 4)
    assert layout.slice("c") == slice(4, 8)
    assert "b" in layout
    assert "d" not in layout


def test_inverse_dynamics_layout() -> None:
    layout = VariableLayout.inverse_dynamics(nv=18, nj=12, n_feet=2)
    assert layout.size == 42
    assert layout.slice("dv") == slice(0, 18)
    assert layout.slice("tau") == slice(18, 30)
    assert layout.wrench(0) == slice(30, 36)
    assert layout.wrench(1) == slice(36, 42)
    assert repr(layout) == "VariableLayout(dv[0:18], tau[18:30], w0[30:36], w1[36:42])"


def test_unknown_block_lists_the_blocks() -> None:
    layout = VariableLayout.inverse_dynamics(nv=6, nj=2, n_feet=1)
    with pytest.raises(WbcError, match=r"'w1' not in the layout; blocks are: dv, tau, w0"):
        layout.wrench(1)


@pytest.mark.parametrize(
    ("blocks", "message"),
    [([("a", 2), ("a", 1)], "appears twice"), ([("a", 2), ("b", 0)], "sizes must be > 0")],
)
def test_bad_blocks_raise(blocks: list[tuple[str, int]], message: str) -> None:
    with pytest.raises(WbcError, match=message):
        VariableLayout(blocks)
