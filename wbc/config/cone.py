"""Parameters of each stance foot's contact wrench cone
(:class:`wbc.constraints.contact_wrench_cone.ContactWrenchCone`), read from a QP strategy's
``constraints.contact_wrench_cone``."""

from __future__ import annotations

from wbc.config.fields import Bool, NonNegativeFloat, PositiveFloat, Record, integer, number

__all__ = ["ConeParams"]


class ConeParams(Record):
    """Contact wrench cone of each foot: COP inside the sole, friction pyramid, minimum force.

    Attributes:
        mu: friction coefficient [-] (> 0).
        n_facets: facets of the friction pyramid (>= 3), an inner approximation.
        f_min: minimum normal force of a stance foot [N].
        yaw_moment: bound the yaw moment (Caron et al. 2015) or leave it free.
        cop_margin: the COP rows use the sole shrunk by this much on every side [m]. With the
            full sole the QP put both feet's COPs on their front edges during the paper's push
            2; MuJoCo's feet then tipped a little and the measured COP fell 1–2 cm short.
        min_share: in double support (outside a step's weight shift) each foot carries at least
            this fraction of the weight, as in ``alpha_split``: with 5 N on it, the unloaded
            foot of a wide stance slid and the robot stepped again and fell (0 <= s < 0.5).
    """

    mu: PositiveFloat = 0.7
    n_facets: integer(ge=3) = 4
    f_min: NonNegativeFloat = 5.0
    yaw_moment: Bool = True
    cop_margin: NonNegativeFloat = 0.01
    min_share: number(ge=0, lt=0.5) = 0.05
