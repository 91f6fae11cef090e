"""Talos legs (12 DOF, nv = 18) built at load time from example-robot-data's installed URDF.

Nothing of Talos is committed here: the URDF and SRDF are read from the installed
``example-robot-data`` data package. The legs-only model keeps ``base_link`` and the two
six-joint leg chains (the same cut as example-robot-data's ``talos_legs`` loader: the upper body is
dropped, not lumped) and strips visuals, collisions, transmissions and Gazebo tags. The very same
URDF text feeds Pinocchio (``buildModelFromXML`` with a free-flyer root) and MuJoCo
(``MjSpec.from_string``), so both sides share one source of kinematics and inertia. MuJoCo then gets
what its URDF importer does not make: a free joint, sole contact boxes and sole sites, simple
capsule/box collision geoms (for fall detection), torque motors with the URDF effort limits, and
the SRDF rotor inertia as joint armature (rotor inertia × gear ratio², also set in Pinocchio).
"""

from __future__ import annotations

import functools
import sys
import xml.etree.ElementTree as ET
from importlib import metadata
from pathlib import Path

import mujoco
import numpy as np
import pinocchio as pin

from wbc.exceptions import ModelError
from wbc.model.description import RobotDescription

__all__ = ["TALOS_LEGS", "legs_urdf_text", "talos_data_dir"]

_SIDES = ("left", "right")
_JOINTS = tuple(f"leg_{side}_{i}_joint" for side in _SIDES for i in range(1, 7))
#: Talos sole (TSID's talos foot: 0.21 m x 0.13 m), centred on the sole frame [m].
_SOLE_HALF = (0.105, 0.065)
_SOLE_HALF_THICKNESS = 0.01


def talos_data_dir() -> Path:
    """Directory ``.../share/example-robot-data/robots/talos_data`` of the installed data package.

    Raises:
        ModelError: example-robot-data is not installed or has no Talos data.
    """
    candidates: list[Path] = []
    try:
        dist = metadata.distribution("example-robot-data")
        candidates.append(Path(str(dist.locate_file("cmeel.prefix/share/example-robot-data"))))
    except metadata.PackageNotFoundError:
        pass
    candidates += [Path(p) / "cmeel.prefix/share/example-robot-data" for p in sys.path if p]
    for root in candidates:
        talos = root / "robots" / "talos_data"
        if (talos / "robots" / "talos_reduced.urdf").is_file():
            return talos
    raise ModelError(
        "talos_legs: example-robot-data's Talos files not found "
        "(install the 'example-robot-data' wheel: pip install example-robot-data)"
    )


def _parse(path: Path) -> ET.Element:
    try:
        return ET.parse(path).getroot()
    except (OSError, ET.ParseError) as exc:
        raise ModelError(f"talos_legs: cannot read {path}: {exc}") from exc


@functools.cache
def legs_urdf_text() -> str:
    """URDF text of the legs-only Talos model (base_link + two leg chains + sole links)."""
    urdf = talos_data_dir() / "robots" / "talos_reduced.urdf"
    root = _parse(urdf)
    joints = root.findall("joint")
    children: dict[str, list[ET.Element]] = {}
    for joint in joints:
        parent = joint.find("parent")
        if parent is None:
            raise ModelError(f"{urdf}: joint {joint.get('name')!r} has no parent")
        children.setdefault(parent.get("link", ""), []).append(joint)
    keep_links = {"base_link"}
    keep_joints: set[str] = set()
    stack = [j for j in children.get("base_link", []) if j.get("name", "").startswith("leg_")]
    while stack:
        joint = stack.pop()
        child = joint.find("child")
        if child is None:
            raise ModelError(f"{urdf}: joint {joint.get('name')!r} has no child")
        keep_joints.add(joint.get("name", ""))
        keep_links.add(child.get("link", ""))
        stack.extend(children.get(child.get("link", ""), []))
    if not set(_JOINTS) <= keep_joints:
        raise ModelError(f"{urdf}: leg joints missing: {sorted(set(_JOINTS) - keep_joints)}")

    out = ET.Element("robot", {"name": "talos_legs"})
    for element in root:
        if element.tag == "link" and element.get("name") in keep_links:
            link = ET.SubElement(out, "link", {"name": element.get("name", "")})
            inertial = element.find("inertial")
            if inertial is not None:
                link.append(inertial)
        elif element.tag == "joint" and element.get("name") in keep_joints:
            out.append(element)
    return ET.tostring(out, encoding="unicode")


@functools.cache
def _srdf_data() -> tuple[dict[str, float], dict[str, float]]:
    """(half-sitting posture, armature) of the leg joints from talos.srdf."""
    srdf = talos_data_dir() / "srdf" / "talos.srdf"
    root = _parse(srdf)
    posture: dict[str, float] = {}
    for state in root.iter("group_state"):
        if state.get("name") == "half_sitting":
            for joint in state.iter("joint"):
                if joint.get("name") in _JOINTS:
                    posture[joint.get("name", "")] = float(joint.get("value", "0"))
    armature: dict[str, float] = {}
    for rotor in root.iter("rotor_params"):
        for joint in rotor.iter("joint"):
            name = joint.get("name", "")
            if name in _JOINTS:
                # reflected rotor inertia [kg m^2] = rotor inertia * gear ratio^2
                armature[name] = (
                    float(joint.get("mass", "0")) * float(joint.get("gear_ratio", "1")) ** 2
                )
    return posture, armature


def _joint_origin(urdf_root: ET.Element, name: str) -> np.ndarray:
    for joint in urdf_root.findall("joint"):
        if joint.get("name") == name:
            origin = joint.find("origin")
            xyz = origin.get("xyz", "0 0 0") if origin is not None else "0 0 0"
            return np.array([float(x) for x in xyz.split()])
    raise ModelError(f"talos_legs: joint {name!r} not found in the URDF")


def _effort_limits(urdf_root: ET.Element) -> dict[str, float]:
    limits = {}
    for joint in urdf_root.findall("joint"):
        limit = joint.find("limit")
        if joint.get("name") in _JOINTS and limit is not None:
            limits[joint.get("name", "")] = float(limit.get("effort", "nan"))
    return limits


def _build_mjspec() -> mujoco.MjSpec:
    text = legs_urdf_text()
    urdf_root = ET.fromstring(text)
    spec = mujoco.MjSpec.from_string(text)
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.autolimits = True
    base = spec.body("base_link")
    base.add_freejoint(name="root")
    _, armature = _srdf_data()
    for name, value in armature.items():
        spec.joint(name).armature = value
    collide = {"contype": 1, "conaffinity": 0}
    base.add_geom(
        name="base_collision",
        type=mujoco.mjtGeom.mjGEOM_BOX,
        size=[0.1, 0.14, 0.08],
        pos=[-0.03, 0.0, -0.1],
        **collide,
    )
    for side in _SIDES:
        sole_offset = _joint_origin(urdf_root, f"leg_{side}_sole_fix_joint")  # in ankle link
        ankle = spec.body(f"leg_{side}_6_link")
        ankle.add_site(name=f"{side}_sole", pos=sole_offset, size=[0.01, 0.01, 0.01])
        ankle.add_geom(
            name=f"{side}_sole",
            type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[_SOLE_HALF[0], _SOLE_HALF[1], _SOLE_HALF_THICKNESS],
            pos=sole_offset + np.array([0.0, 0.0, _SOLE_HALF_THICKNESS]),
            friction=[1.0, 0.02, 0.001],
            **collide,
        )
        knee = _joint_origin(urdf_root, f"leg_{side}_4_joint")  # knee in hip-pitch link
        ankle_in_shank = _joint_origin(urdf_root, f"leg_{side}_5_joint")
        spec.body(f"leg_{side}_3_link").add_geom(
            name=f"{side}_thigh_collision",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=np.concatenate([np.zeros(3), knee]),
            size=[0.06, 0.0, 0.0],
            **collide,
        )
        spec.body(f"leg_{side}_4_link").add_geom(
            name=f"{side}_shank_collision",
            type=mujoco.mjtGeom.mjGEOM_CAPSULE,
            fromto=np.concatenate([np.zeros(3), 0.85 * ankle_in_shank]),
            size=[0.05, 0.0, 0.0],
            **collide,
        )
    for name, effort in _effort_limits(urdf_root).items():
        spec.add_actuator(
            name=name,
            target=name,
            trntype=mujoco.mjtTrn.mjTRN_JOINT,
            ctrllimited=True,
            ctrlrange=[-effort, effort],
            gear=[1.0, 0, 0, 0, 0, 0],
        )
    return spec


def _build_pinocchio() -> pin.Model:
    model = pin.buildModelFromXML(legs_urdf_text(), pin.JointModelFreeFlyer())
    _, armature = _srdf_data()
    values = model.armature.copy()
    for name, value in armature.items():
        joint = model.joints[model.getJointId(name)]
        values[joint.idx_v] = value
    model.armature = values
    return model


def _standing_posture() -> dict[str, float]:
    posture, _ = _srdf_data()
    return dict(posture)


TALOS_LEGS = RobotDescription(
    name="talos_legs",
    summary="PAL Robotics Talos, legs only, from example-robot-data's URDF (12 DOF)",
    build_mjspec=_build_mjspec,
    build_pinocchio=_build_pinocchio,
    joint_names=_JOINTS,
    base_body="base_link",
    push_body="base_link",
    standing_posture=_standing_posture,
    source="example-robot-data: robots/talos_data/robots/talos_reduced.urdf (legs kept)",
)
