"""The world around a robot: a flat ground plane and a light, added to the robot's MjSpec."""

from __future__ import annotations

import mujoco

__all__ = ["GROUND_GEOM", "add_ground"]

#: Name of the ground geom (contype 1, conaffinity 1: collides with every robot geom).
GROUND_GEOM = "ground"


def add_ground(spec: mujoco.MjSpec, friction: float = 1.0) -> mujoco.MjSpec:
    """Add a ground plane at z = 0 and a light to ``spec`` (in place) and return it.

    Args:
        spec: robot spec (no ground yet).
        friction: sliding friction coefficient of the ground [-]; MuJoCo uses the max of the two
            geoms' coefficients.
    """
    spec.worldbody.add_geom(
        name=GROUND_GEOM,
        type=mujoco.mjtGeom.mjGEOM_PLANE,
        size=[0.0, 0.0, 0.05],
        contype=1,
        conaffinity=1,
        friction=[friction, 0.02, 0.001],
        rgba=[0.8, 0.8, 0.8, 1.0],
    )
    spec.worldbody.add_light(name="sun", pos=[0.0, 0.0, 4.0], dir=[0.0, 0.0, -1.0])
    return spec
