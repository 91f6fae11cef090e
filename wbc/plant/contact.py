"""Measured contact wrenches and centres of pressure from MuJoCo's contact solver.

Per contact, the constraint force in the contact frame (what ``mj_contactForce`` returns; with
elliptic cones it is ``efc_force`` at the contact's ``efc_address``); ``contact.frame`` holds the
frame's axes as rows (normal first), so :math:`f_{world} = F^T f_{contact}`. That force is the one
exerted on ``geom2``; it is negated when the sole is ``geom1``. Forces are summed per foot as a
wrench about the sole frame origin :math:`o` in world axes,
:math:`m_o = \\sum_i (p_i - o) \\times f_i`. The COP on the ground plane :math:`z = z_g` is the
point where the horizontal moment vanishes:

.. math::
   x_{cop} = o_x - \\frac{m_y + (o_z - z_g) f_x}{f_z}, \\qquad
   y_{cop} = o_y + \\frac{m_x - (o_z - z_g) f_y}{f_z}

trusted only when :math:`f_z` exceeds a minimum normal force (NaN otherwise). ``cfrc_ext`` is not
used: it includes the pushes.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

__all__ = ["ContactMeasurement", "ContactSensor"]


@dataclass(frozen=True)
class ContactMeasurement:
    """Contact state after one control tick (forces that acted during the tick).

    Attributes:
        wrench_feet_world: per foot (force, moment about the sole frame origin), world axes,
            shape (n_feet, 6) [N, N m].
        cop_feet_world: per-foot COP on the ground, shape (n_feet, 3) [m]; NaN if unloaded.
        cop_world: whole-robot COP on the ground, shape (3,) [m]; NaN if no load.
        normal_force: per-foot normal (z) force, shape (n_feet,) [N].
        other_contact: a robot geom other than the soles touches the ground.
        n_contacts: number of active MuJoCo contacts.
    """

    wrench_feet_world: np.ndarray
    cop_feet_world: np.ndarray
    cop_world: np.ndarray
    normal_force: np.ndarray
    other_contact: bool
    n_contacts: int

    @property
    def in_contact(self) -> np.ndarray:
        """Per-foot loaded flag, shape (n_feet,)."""
        return ~np.isnan(self.cop_feet_world[:, 0])

    @property
    def force_total_world(self) -> np.ndarray:
        """Sum of the feet's contact forces [N], shape (3,)."""
        return self.wrench_feet_world[:, :3].sum(axis=0)


class ContactSensor:
    """Turns MuJoCo contacts between the ground and the soles into foot wrenches and COPs.

    Args:
        model: compiled MuJoCo model (robot + ground).
        sole_geoms: geom ids of the soles, foot order (left, right).
        sole_sites: site ids of the sole frames, same order.
        ground_geom: geom id of the ground.
        min_normal_force: below this a foot's COP is NaN [N].
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        sole_geoms: tuple[int, ...],
        sole_sites: tuple[int, ...],
        ground_geom: int,
        min_normal_force: float = 5.0,
    ) -> None:
        self._model = model
        self._sites = np.asarray(sole_sites)
        self._ground = ground_geom
        self._ground_z = float(model.geom_pos[ground_geom][2])
        self.min_normal_force = min_normal_force
        # geom -> foot index; -1: robot geom that is not a sole; -2: ground or world geoms.
        self._foot_of_geom = np.full(model.ngeom, -1, dtype=np.intp)
        self._foot_of_geom[model.geom_bodyid == 0] = -2
        for foot, geom in enumerate(sole_geoms):
            self._foot_of_geom[geom] = foot
        self._n_feet = len(sole_geoms)
        self._foot_of_geom_list: list[int] = self._foot_of_geom.tolist()
        if model.opt.cone != mujoco.mjtCone.mjCONE_ELLIPTIC:
            raise ValueError("ContactSensor needs elliptic friction cones (opt.cone)")

    def measure(self, data: mujoco.MjData) -> ContactMeasurement:
        """Measure the contact forces of the last ``mj_step`` from ``data``.

        Requires elliptic friction cones (``opt.cone = mjCONE_ELLIPTIC``): then the three
        constraint rows of a ``condim = 3`` contact are its force in the contact frame
        (normal, tangent 1, tangent 2), read straight from ``efc_force``. The few contacts
        (about four per sole) are summed in plain Python on lists: for arrays this small that is
        several times faster than NumPy calls.
        """
        n_feet = self._n_feet
        F = [[0.0, 0.0, 0.0] for _ in range(n_feet)]
        M = [[0.0, 0.0, 0.0] for _ in range(n_feet)]  # moments about the world origin
        other = False
        ncon = data.ncon
        if ncon:
            contact = data.contact
            geoms = contact.geom[:ncon].tolist()
            addresses = contact.efc_address[:ncon].tolist()
            frames = contact.frame[:ncon].tolist()
            positions = contact.pos[:ncon].tolist()
            efc = data.efc_force[: data.nefc].tolist()
            foot_of_geom, ground = self._foot_of_geom_list, self._ground
            for i in range(ncon):
                g1, g2 = geoms[i]
                if g1 == ground:
                    foot, sign = foot_of_geom[g2], 1.0
                elif g2 == ground:
                    foot, sign = foot_of_geom[g1], -1.0
                else:
                    continue
                if foot < 0:
                    other = other or foot == -1
                    continue
                a = addresses[i]
                fn, f1, f2 = sign * efc[a], sign * efc[a + 1], sign * efc[a + 2]
                n0, n1, n2, t0, t1, t2, s0, s1, s2 = frames[i]
                fx = fn * n0 + f1 * t0 + f2 * s0
                fy = fn * n1 + f1 * t1 + f2 * s1
                fz = fn * n2 + f1 * t2 + f2 * s2
                px, py, pz = positions[i]
                Ff, Mf = F[foot], M[foot]
                Ff[0] += fx
                Ff[1] += fy
                Ff[2] += fz
                Mf[0] += py * fz - pz * fy
                Mf[1] += pz * fx - px * fz
                Mf[2] += px * fy - py * fx
        origins = data.site_xpos[self._sites].tolist()
        rows, cop_rows = [], []
        tfx = tfy = tfz = tmx = tmy = 0.0
        for k in range(n_feet):
            (fx, fy, fz), (mx, my, mz), (ox, oy, oz) = F[k], M[k], origins[k]
            # moment about the sole origin: m_o = m_0 - o × f
            rows.append(
                (
                    fx,
                    fy,
                    fz,
                    mx - (oy * fz - oz * fy),
                    my - (oz * fx - ox * fz),
                    mz - (ox * fy - oy * fx),
                )
            )
            cop_rows.append(self._cop(fx, fy, fz, mx, my))
            tfx, tfy, tfz, tmx, tmy = tfx + fx, tfy + fy, tfz + fz, tmx + mx, tmy + my
        wrench = np.array(rows)
        cops = np.array(cop_rows)
        cop = self._cop(tfx, tfy, tfz, tmx, tmy)
        return ContactMeasurement(
            wrench_feet_world=wrench,
            cop_feet_world=cops,
            cop_world=np.array(cop),
            normal_force=wrench[:, 2].copy(),
            other_contact=other,
            n_contacts=int(ncon),
        )

    def _cop(self, fx: float, fy: float, fz: float, mx: float, my: float) -> tuple[float, ...]:
        """COP on the ground of a wrench whose moment (mx, my, ·) is about the world origin."""
        if fz < self.min_normal_force:
            return (np.nan, np.nan, np.nan)
        zg = self._ground_z
        # the module formula with the origin o = (0, 0, 0): o_z - z_g = -z_g
        return ((-my + zg * fx) / fz, (mx + zg * fy) / fz, zg)
