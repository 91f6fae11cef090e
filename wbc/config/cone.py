"""Parameters of each stance foot's contact wrench cone
(:class:`wbc.constraints.contact_wrench_cone.ContactWrenchCone`), read from a QP strategy's
``constraints.contact_wrench_cone``."""

from __future__ import annotations

from wbc.config.fields import Bool, NonNegativeFloat, Record, integer, number

__all__ = ["MAX_FACETS", "MAX_FRICTION", "ConeParams"]

MAX_FRICTION = 2.0
"""Largest friction coefficient μ [-]. Dry friction between a sole and a floor stays below about
1.5 (rubber on dry concrete is about 1; the plant's ground is 1); a larger μ asks for tangential
forces no ground gives, and a huge one makes the friction rows of the QP ill-conditioned."""

MAX_FACETS = 32
"""Most facets of the friction pyramid. The inner pyramid of n facets keeps cos(π/n) of the
cone's friction (0.92 at 8, 0.995 at 32); each facet is one QP row per foot, and 100,000 facets
aborted the process inside the solver's C++ code."""


class ConeParams(Record):
    """Contact wrench cone of each foot: COP inside the sole, friction pyramid, minimum force.

    Attributes:
        mu: friction coefficient [-], 0 < μ <= :data:`MAX_FRICTION` (2: beyond any real sole).
        n_facets: facets of the friction pyramid, an inner approximation, 3 to
            :data:`MAX_FACETS` (32: within 0.5 % of the cone).
        f_min: minimum normal force of a stance foot [N]; at most half the robot's weight
            (both feet of a double stance carry m g between them), checked once the robot is
            loaded (:func:`wbc.model.checks.check_scenario`).
        yaw_moment: bound the yaw moment (Caron et al. 2015) or leave it free.
        cop_margin: the COP rows use the sole shrunk by this much on every side [m]. With the
            full sole the QP put both feet's COPs on their front edges during the paper's push
            2; MuJoCo's feet then tipped a little and the measured COP fell 1–2 cm short.
        min_share: in double support (outside a step's weight shift) each foot carries at least
            this fraction of the weight, as in ``alpha_split``: with 5 N on it, the unloaded
            foot of a wide stance slid and the robot stepped again and fell (0 <= s < 0.5).
        shift_cap: during a step's weight shift the foot about to lift off carries at most its
            α share of the vertical force, :math:`f_z \\le \\max(f_{min}, \\alpha_i F_{act,z})`
            (the unloading ``alpha_split`` gets by construction, as a bound), so that it unloads
            before lift-off; false: only the soft wrench regularisation pulls toward it (the QP
            then kept 95–127 N on that foot until the stepping logic's time-out).
    """

    mu: number(gt=0, le=MAX_FRICTION) = 0.7
    n_facets: integer(ge=3, le=MAX_FACETS) = 4
    f_min: NonNegativeFloat = 5.0
    yaw_moment: Bool = True
    cop_margin: NonNegativeFloat = 0.01
    min_share: number(ge=0, lt=0.5) = 0.05
    shift_cap: Bool = True
