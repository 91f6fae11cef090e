"""reachable_com_height against the geometry it promises: at the bound the binding leg is
extended exactly to κL and no stance leg beyond it; a swing leg does not count."""

from __future__ import annotations

import numpy as np
import pytest

from wbc.balance.reach import reachable_com_height


def _leg_extensions(com, target, z, hips, ankles):
    offsets = hips - com
    moved_hips = np.column_stack([target + offsets[:, :2], z + offsets[:, 2]])
    return np.linalg.norm(moved_hips - ankles, axis=1)


@pytest.mark.parametrize("seed", range(20))
def test_bound_extends_the_binding_leg_to_kappa_l(seed: int) -> None:
    rng = np.random.default_rng(seed)
    com = np.array([0.0, 0.0, 0.85]) + rng.uniform(-0.05, 0.05, 3)
    hips = com + np.array([[0.0, 0.1, 0.05], [0.0, -0.1, 0.05]]) + rng.uniform(-0.02, 0.02, (2, 3))
    ankles = np.array([[0.05, 0.12, 0.09], [-0.1, -0.3, 0.09]]) + rng.uniform(-0.05, 0.05, (2, 3))
    target = rng.uniform(-0.2, 0.2, 2)
    L, kappa = 0.84, 0.97
    z = reachable_com_height(com, target, hips, ankles, (True, True), L, kappa)
    ext = _leg_extensions(com, target, z, hips, ankles)
    assert np.max(ext) == pytest.approx(kappa * L, abs=1e-9)
    # just above the bound a leg is over-extended; just below, none is
    assert np.max(_leg_extensions(com, target, z + 1e-4, hips, ankles)) > kappa * L
    assert np.max(_leg_extensions(com, target, z - 1e-4, hips, ankles)) < kappa * L


def test_swing_leg_is_ignored_and_no_stance_means_no_bound() -> None:
    com = np.array([0.0, 0.0, 0.85])
    hips = np.array([[0.0, 0.1, 0.9], [0.0, -0.1, 0.9]])
    ankles = np.array([[0.0, 0.1, 0.09], [0.0, -0.6, 0.09]])  # right ankle far out
    both = reachable_com_height(com, com[:2], hips, ankles, (True, True), 0.84, 0.97)
    left = reachable_com_height(com, com[:2], hips, ankles, (True, False), 0.84, 0.97)
    assert left > both
    # the left leg alone: straight below the hip, so the bound is ankle + κL - hip offset
    assert left == pytest.approx(0.09 + 0.97 * 0.84 - 0.05, abs=1e-12)
    assert reachable_com_height(com, com[:2], hips, ankles, (False, False), 0.84, 0.97) == np.inf
