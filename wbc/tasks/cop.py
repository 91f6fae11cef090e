"""CopTask: the ground centre of pressure of the total contact wrench at a desired point.

Let foot i transmit :math:`w_i = (f_i, m_i)` (world axes, moment about its sole origin
:math:`o_i`) and :math:`P = (p^d_x, p^d_y, z_g)` be the desired COP on the ground plane
:math:`z = z_g`. The total moment about P is

.. math:: m_P = \\sum_i \\left[ m_i + (o_i - P) \\times f_i \\right]

and the COP is the point of the plane about which the horizontal moment vanishes. With
:math:`r_i = o_i - P`, :math:`(r \\times f)_x = r_y f_z - r_z f_y` and
:math:`(r \\times f)_y = r_z f_x - r_x f_z`, so the two residual rows, linear in the wrench
blocks only, are

.. math::
   \\begin{aligned}
   m_{P,x} &= \\sum_i m_{i,x} - r_{i,z} f_{i,y} + r_{i,y} f_{i,z} \\\\
   m_{P,y} &= \\sum_i m_{i,y} + r_{i,z} f_{i,x} - r_{i,x} f_{i,z}
   \\end{aligned}
   \\qquad (b = 0).

Sign convention and meaning: writing the total wrench about the world origin as :math:`(f, m_O)`,
:math:`m_P = m_O - P \\times f`, so the COP p (where :math:`m_{p,xy} = 0`) is
:math:`p_x = (z_g f_x - m_{O,y}) / f_z`, :math:`p_y = (z_g f_y + m_{O,x}) / f_z`, and the
residual is

.. math:: (m_{P,x},\\, m_{P,y}) = f_z\\,(p_y - p^d_y,\\; p^d_x - p_x) \\quad [N\\,m],

zero exactly when the COP is at :math:`p^d` (for :math:`f_z \\ne 0`); the cost is
:math:`\\tfrac12 w f_z^2 \\lVert p - p^d \\rVert^2`. Every wrench block of the layout counts: a
strategy zeroes a swing foot's columns (``wbc_qp``'s formulation does it for every task but the
wrench regularisation, after :meth:`update`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from wbc.exceptions import WbcError
from wbc.model.robot_model import RobotModel
from wbc.qp.layout import VariableLayout
from wbc.tasks.base import Task, count_feet, vector_parameter

__all__ = ["CopTask"]


class CopTask(Task):
    """Ground COP of the total contact wrench at :math:`p^d`, 2 rows [N m].

    Args:
        layout: decision-vector layout (uses every ``w{i}`` block).
        weight: weight [1/(N m)²], scalar or per row (2,).
        priority: hierarchy level.
        name: label.

    Raises:
        WbcError: the layout has no wrench block.
        ReferenceNotSet: :meth:`update` before :meth:`set_reference` (no neutral COP).
    """

    def __init__(
        self,
        layout: VariableLayout,
        *,
        weight: ArrayLike,
        priority: int,
        name: str = "cop",
    ) -> None:
        super().__init__(layout, 2, weight=weight, priority=priority, name=name)
        self.n_feet = count_feet(layout)
        if self.n_feet == 0:
            raise WbcError(f"{name}: the layout has no wrench block w0; blocks: {layout.names}")
        self._wrench = [layout.wrench(i) for i in range(self.n_feet)]
        self.point = np.zeros(3)  # P = (p_x, p_y, z_ground) [m]
        self._cop, self._height = self.point[:2], self.point[2:]  # its views (2,), (1,)
        # The rows' wrench columns, one (2, 6) block per foot: [[0, -r_z, r_y, 1, 0, 0],
        # [r_z, 0, -r_x, 0, 1, 0]], are one product K [r_0, …, r_{n-1}, 1] with K (2, 6 n, 3 n + 1)
        # constant (entries ±1: the product is exact).
        n = self.n_feet
        start, stop = self._wrench[0].start, self._wrench[-1].stop
        contiguous = all(w.start == start + 6 * i for i, w in enumerate(self._wrench))
        self._span = slice(start, stop) if contiguous else None  # every wrench block at once
        K = np.zeros((2, 6 * n, 3 * n + 1))
        for i in range(n):
            K[0, 6 * i + 1, 3 * i + 2] = -1.0  # m_P,x = m_x - r_z f_y + r_y f_z
            K[0, 6 * i + 2, 3 * i + 1] = 1.0
            K[0, 6 * i + 3, 3 * n] = 1.0
            K[1, 6 * i + 0, 3 * i + 2] = 1.0  # m_P,y = m_y + r_z f_x - r_x f_z
            K[1, 6 * i + 2, 3 * i + 0] = -1.0
            K[1, 6 * i + 4, 3 * n] = 1.0
        self._K = K
        self._r_aug = np.zeros(3 * n + 1)  # [r_0, …, r_{n-1}, 1]
        self._r_aug[-1] = 1.0
        self._r = self._r_aug[:-1].reshape(n, 3)  # r_i = o_i - P (n_feet, 3) [m], a view
        self._rows = np.zeros((2, 6 * n))  # the rows when the blocks are not contiguous

    def set_reference(self, cop: ArrayLike, ground_height: float = 0.0) -> None:
        """Desired COP.

        Args:
            cop: :math:`(p^d_x, p^d_y)` (2,) [m], world.
            ground_height: height :math:`z_g` of the ground plane [m].
        """
        vector_parameter(cop, 2, f"{self.name}: cop", out=self._cop)
        vector_parameter(ground_height, 1, f"{self.name}: ground_height", out=self._height)
        self._mark_reference_set()

    def _check_model(self, model: RobotModel) -> None:
        if len(model.sole_frame_ids) < self.n_feet:
            raise WbcError(
                f"{self.name}: layout has {self.n_feet} wrench blocks, "
                f"the model {len(model.sole_frame_ids)} soles"
            )

    def _fill(self, model: RobotModel) -> None:
        np.subtract(model.sole_positions[: self.n_feet], self.point, out=self._r)
        A = self.objective.A
        if self._span is not None:
            np.matmul(self._K, self._r_aug, out=A[:, self._span])
        else:
            rows = self._rows
            np.matmul(self._K, self._r_aug, out=rows)
            for i, block in enumerate(self._wrench):
                A[:, block] = rows[:, 6 * i : 6 * i + 6]
        if self._constants_needed():
            self.objective.b[:] = 0.0
