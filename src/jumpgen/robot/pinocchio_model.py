"""Pinocchio's model of a maker's file (or of an MJCF written for jumpgen), with a free base.

Pinocchio loads the maker's file itself, never MuJoCo's conversion of it: a URDF as
`jumpgen.robot.urdf.pinocchio_urdf_text` gives it (the tree MuJoCo reads too, continuous
joints as revolute) with a free flyer, an MJCF by ``buildModelFromMJCF`` (a free flyer added
when the MJCF has none). The converter (`jumpgen.robot.model_import`) orders MuJoCo's joints
as this model's, and the loader (`jumpgen.robot.loading`) checks the two by name.
"""

from __future__ import annotations

from pathlib import Path

import pinocchio as pin

from jumpgen.errors import RobotSpecError
from jumpgen.robot.packages import is_urdf
from jumpgen.robot.urdf import NO_REPAIRS, Repairs, pinocchio_urdf_text


def pinocchio_model(source: Path, repairs: Repairs = NO_REPAIRS) -> pin.Model:
    """Pinocchio's model of a URDF or MJCF with a free base (the MJCF's own free joint).

    Args:
        source: The URDF (``.urdf``) or MJCF file.
        repairs: What to repair in a URDF (`jumpgen.robot.urdf.Repairs`).

    Raises:
        RobotSpecError: The file does not load ("Pinocchio cannot load ..."), or a URDF
            check fails (`jumpgen.robot.urdf.read_urdf`).
    """
    try:
        if is_urdf(source):
            text, _continuous = pinocchio_urdf_text(source, repairs)
            return pin.buildModelFromXML(text, pin.JointModelFreeFlyer())
        # The MJCF <freejoint> becomes a JointModelFreeFlyer; passing a root joint would add
        # a second one on top of it, so the one-argument form is the right call.
        model = pin.buildModelFromMJCF(str(source))
        if model.njoints < 2 or model.joints[1].shortname() != "JointModelFreeFlyer":
            model = pin.buildModelFromMJCFAndRootJoint(
                str(source), pin.JointModelFreeFlyer(), "root"
            )
        return model
    except (RuntimeError, ValueError) as exc:
        raise RobotSpecError(f"Pinocchio cannot load {source}: {str(exc).strip()}") from None


def pinocchio_joint_names(model: pin.Model) -> tuple[str, ...]:
    """The model's joint names after its free flyer, in Pinocchio's (configuration) order."""
    return tuple(model.names[2:])


__all__ = ["pinocchio_joint_names", "pinocchio_model"]
