"""The configuration a drafted spec names: the paper's experiment scaled to the robot.

``jumpgen robot init`` writes it beside the spec (``<spec name>.config.toml``) and the spec
names it (``config = ...``), as ``robots/g1/robot.toml`` names ``configs/g1.toml``:

* by mass, from the paper's robot (the configuration's defaults are for its
  `PAPER_MASS_KG`): the leg spring keeps its natural frequency (``slip.stiffness_n_per_m``
  times m / 60 kg) and the knee target its power per kilogram
  (``calibration.knee_power_target_w`` times m / 60 kg), each rounded to a whole number;
* by each arm joint's sign: the default keyframes are written for the built-in robot, whose
  shoulder rotates about +y (+ swings the arm back) and whose elbow flexes towards its range's
  negative side. A shoulder about −y gets them negated, an elbow whose range is longer on the
  positive side (the G1's [−1.05, 2.09] rad) too; each is then kept `KEYFRAME_MARGIN_RAD` inside
  the range both sides allow (the G1's elbow top keyframe 2.1 → 2.044 rad).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco

from jumpgen.config.params import ArmParams, CalibrationParams, SlipParams
from jumpgen.robot.model import Robot
from jumpgen.vocabulary import ROLES, Role

PAPER_MASS_KG = 60.0
"""The mass of the paper's WATHLETE-1 class robot, for which the defaults are set [kg]."""
KEYFRAME_MARGIN_RAD = 0.05
"""A scaled keyframe stays this far inside its joint's range [rad]."""


@dataclass(frozen=True)
class ScaledConfig:
    """The values a draft's configuration sets.

    Attributes:
        mass_kg: The robot's mass [kg].
        stiffness_n_per_m: Leg spring stiffness [N/m].
        knee_power_target_w: Calibration target of the knee peak [W].
        shoulder_keyframes_rad: Shoulder pitch keyframes [rad].
        elbow_keyframes_rad: Elbow pitch keyframes [rad].
        shoulder_sign: +1 or −1: the default keyframes' sign on this shoulder.
        elbow_sign: +1 or −1: the default keyframes' sign on this elbow.
    """

    mass_kg: float
    stiffness_n_per_m: float
    knee_power_target_w: float
    shoulder_keyframes_rad: tuple[float, float, float]
    elbow_keyframes_rad: tuple[float, float, float]
    shoulder_sign: float
    elbow_sign: float


def _role_range(robot: Robot, role: Role) -> tuple[float, float]:
    lo, hi = robot.role_ranges_rad[ROLES.index(role)]
    return float(lo), float(hi)


def _fit(values: tuple[float, float, float], sign: float, lo: float, hi: float) -> list[float]:
    low, high = lo + KEYFRAME_MARGIN_RAD, hi - KEYFRAME_MARGIN_RAD
    return [round(min(max(sign * v, low), high), 4) + 0.0 for v in values]


def _shoulder_sign(robot: Robot) -> float:
    """+1 when the left shoulder rotates about +y at the stance, −1 about −y."""
    model = robot.mj_model
    data = mujoco.MjData(model)
    data.qpos[:] = robot.stance_qpos(0.0, 0.0)
    mujoco.mj_kinematics(model, data)
    joint = robot.spec.roles[Role.SHOULDER].left
    return 1.0 if float(data.xaxis[model.joint(joint).id, 1]) >= 0 else -1.0


def scaled_config(robot: Robot) -> ScaledConfig:
    """The paper's experiment scaled to `robot` (see the module text)."""
    scale = robot.mass_kg / PAPER_MASS_KG
    arm = ArmParams()
    shoulder_sign = _shoulder_sign(robot)
    lo, hi = _role_range(robot, Role.ELBOW)
    elbow_sign = -1.0 if abs(hi) > abs(lo) else 1.0
    shoulder = _fit(arm.shoulder_keyframes_rad, shoulder_sign, *_role_range(robot, Role.SHOULDER))
    elbow = _fit(arm.elbow_keyframes_rad, elbow_sign, lo, hi)
    return ScaledConfig(
        mass_kg=robot.mass_kg,
        stiffness_n_per_m=float(round(SlipParams().stiffness_n_per_m * scale)),
        knee_power_target_w=float(round(CalibrationParams().knee_power_target_w * scale)),
        shoulder_keyframes_rad=(shoulder[0], shoulder[1], shoulder[2]),
        elbow_keyframes_rad=(elbow[0], elbow[1], elbow[2]),
        shoulder_sign=shoulder_sign,
        elbow_sign=elbow_sign,
    )


def config_file_name(spec_out: Path) -> str:
    """The file name of a draft's configuration, beside the spec (``robot.config.toml``)."""
    return f"{spec_out.stem}.config.toml"


def config_text(cfg: ScaledConfig, robot_name: str) -> str:
    """The TOML text of a draft's configuration (commented: where each number comes from)."""

    def vec(values: tuple[float, float, float]) -> str:
        return "[" + ", ".join(repr(v) for v in values) + "]"

    paper = SlipParams().stiffness_n_per_m, CalibrationParams().knee_power_target_w
    arm = ArmParams()
    signs = {1.0: "as", -1.0: "negated from"}
    lines = [
        f"# The paper's experiment scaled to {robot_name} ({cfg.mass_kg:.3f} kg), drafted by",
        "# `jumpgen robot init`; the spec beside it names this file (config = ...).",
        f"# By mass from the paper's {PAPER_MASS_KG:g} kg robot: the leg spring keeps its natural",
        f"# frequency (k = {paper[0]:g} N/m x {cfg.mass_kg:.3f}/{PAPER_MASS_KG:g}) and the knee "
        "target its power",
        f"# per kilogram ({paper[1]:g} W x {cfg.mass_kg:.3f}/{PAPER_MASS_KG:g}).",
        "[slip]",
        f"stiffness_n_per_m = {cfg.stiffness_n_per_m!r}",
        "",
        "[calibration]",
        f"knee_power_target_w = {cfg.knee_power_target_w!r}",
        "",
        "# The arm keyframes: the defaults (built-in robot: "
        f"shoulder {list(arm.shoulder_keyframes_rad)},",
        f"# elbow {list(arm.elbow_keyframes_rad)} rad) {signs[cfg.shoulder_sign]} the shoulder's "
        f"sign and {signs[cfg.elbow_sign]} the elbow's",
        f"# (its flexion side), each kept {KEYFRAME_MARGIN_RAD} rad inside the range both sides "
        "allow.",
        "[arm]",
        f"shoulder_keyframes_rad = {vec(cfg.shoulder_keyframes_rad)}",
        f"elbow_keyframes_rad = {vec(cfg.elbow_keyframes_rad)}",
    ]
    return "\n".join(lines) + "\n"


__all__ = [
    "KEYFRAME_MARGIN_RAD",
    "PAPER_MASS_KG",
    "ScaledConfig",
    "config_file_name",
    "config_text",
    "scaled_config",
]
