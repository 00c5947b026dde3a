# ruff: noqa: D102, D103  (small generator helpers; the module docstring explains them)
"""Generate the built-in WATHLETE-1-class humanoid MJCF from the anthropometric table.

The committed ``src/jumpgen/robot/data/wathlete/wathlete.xml`` is the source of truth; this
script documents how its numbers were obtained and regenerates it:

    .venv/bin/python tools/make_wathlete.py

It also makes the second robot of the tests, a smaller humanoid with other joint names
(``tests/data/compact/compact.xml``, checked by tests/robot/test_second_robot.py):

    .venv/bin/python tools/make_wathlete.py --height 1.55 --mass 48 --name compact \
        --rename l_=left_ r_=right_ waist_pitch=torso_pitch --ankle-dorsiflexion -0.6 \
        --out tests/data/compact/compact.xml

(the compact robot keeps the first dorsiflexion limit, -0.6 rad; the built-in robot's -0.8 rad
is the weight-bearing lunge test's, docs/robot.md).

Sources (see docs/robot.md): de Leva (1996), J. Biomech. 29(9):1223-1230, Table 4 (male);
Winter, Biomechanics and Motor Control of Human Movement, Fig. 4.1 (ankle height 0.039 H,
shoulder joint 0.182 H below the vertex, shoulder width 0.259 H).
"""

from __future__ import annotations

import argparse
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

H = 1.70  # stature [m]
MASS = 60.0  # [kg]
S = H / 1.741  # de Leva male reference stature 1741 mm

OUT = Path(__file__).resolve().parents[1] / "src/jumpgen/robot/data/wathlete/wathlete.xml"


@dataclass(frozen=True)
class Seg:
    """One de Leva segment: length [mm at 1741 mm], mass [%], CM [% from proximal], r [%]."""

    length_mm: float
    mass_pct: float
    cm_pct: float
    r_sag: float
    r_trans: float
    r_long: float

    @property
    def L(self) -> float:
        return self.length_mm * 1e-3 * S

    @property
    def m(self) -> float:
        return self.mass_pct * 1e-2 * MASS


# de Leva 1996 Table 4, male. Head: VERT-CERV endpoint (242.9 mm, CM 50.02 %, r 30.3/31.5/26.1),
# which is the same CM and inertia as the VERT-MIDG figures (203.3 mm, 59.76 %, 36.2/37.6/31.2).
# Upper trunk: CERV-XYPH (242.1 mm, CM 50.66 %, r 50.5/32.0/46.5), the same body as the
# SUPR-XYPH figures (170.7 mm, 29.99 %, 71.6/45.4/65.9).
HEAD = Seg(242.9, 6.94, 50.02, 30.3, 31.5, 26.1)
UPT = Seg(242.1, 15.96, 50.66, 50.5, 32.0, 46.5)
MIDT = Seg(215.5, 16.33, 45.02, 48.2, 38.3, 46.8)
LOWT = Seg(145.7, 11.17, 61.15, 61.5, 55.1, 58.7)
UARM = Seg(281.7, 2.71, 57.72, 28.5, 26.9, 15.8)
FARM = Seg(268.9, 1.62, 45.74, 27.6, 26.5, 12.1)
HAND = Seg(86.2, 0.61, 79.00, 62.8, 51.3, 40.1)
THIGH = Seg(422.2, 14.16, 40.95, 32.9, 32.9, 14.9)
SHANK = Seg(434.0, 4.33, 44.59, 25.5, 24.9, 10.3)
FOOT = Seg(258.1, 1.37, 44.15, 25.7, 24.5, 12.4)

ANKLE_H = 0.039 * H  # Winter
SJC_BELOW_VERTEX = 0.182 * H  # Winter: shoulder height 0.818 H
SHOULDER_Y = 0.259 * H / 2 - 0.035  # Winter biacromial width, joint centre 35 mm medial
HIP_Y = 0.09  # hip joint centre half-spacing (adult male inter-HJC ~0.18 m)
HEEL_X, TOE_X = -0.04, 0.16  # contact sphere centres relative to the ankle [m]
HEEL_BACK_X = -0.06  # back of the heel relative to the ankle [m]
SPHERE_R = 0.02
LINK_M = {"hip": 0.1, "waist": 0.1, "shoulder": 0.05, "ankle": 0.05}  # intermediate links
LINK_R = 0.03  # radius of the solid sphere giving the intermediate links' inertia

ARMATURE = {"leg": 0.02, "waist": 0.02, "arm": 0.01}
DAMPING = 0.1
KP = 3000.0
VEL = 15.0


def seg_inertia(seg: Seg, along: str = "z") -> np.ndarray:
    """Principal inertia about the CM, body axes (sagittal->x, transverse->y, long->z)."""
    ix, iy, iz = (seg.m * (r * 1e-2 * seg.L) ** 2 for r in (seg.r_sag, seg.r_trans, seg.r_long))
    if along == "x":  # foot: longitudinal axis along x, sagittal-plane r about z
        ix, iz = iz, ix
    return np.diag([ix, iy, iz])


def shift(m: float, c: np.ndarray, Ic: np.ndarray) -> np.ndarray:
    """Inertia about the frame origin of a mass m with CM c and inertia Ic about its CM."""
    return Ic + m * (float(c @ c) * np.eye(3) - np.outer(c, c))


@dataclass(frozen=True)
class Inertial:
    """Rigid-body inertial data in a body frame."""

    m: float
    c: np.ndarray
    Ic: np.ndarray

    def __add__(self, o: Inertial) -> Inertial:
        m = self.m + o.m
        c = (self.m * self.c + o.m * o.c) / m
        J = shift(self.m, self.c, self.Ic) + shift(o.m, o.c, o.Ic)
        return Inertial(m, c, J - m * (float(c @ c) * np.eye(3) - np.outer(c, c)))

    def __sub__(self, o: Inertial) -> Inertial:
        m = self.m - o.m
        c = (self.m * self.c - o.m * o.c) / m
        J = shift(self.m, self.c, self.Ic) - shift(o.m, o.c, o.Ic)
        return Inertial(m, c, J - m * (float(c @ c) * np.eye(3) - np.outer(c, c)))

    def moved(self, d: np.ndarray) -> Inertial:
        return Inertial(self.m, self.c + d, self.Ic)

    def xml(self) -> str:
        I = self.Ic
        off = max(abs(I[0, 1]), abs(I[0, 2]), abs(I[1, 2]))
        pos = " ".join(f"{v:.6g}" if abs(v) > 1e-12 else "0" for v in self.c)
        if off < 1e-12:
            d = " ".join(f"{v:.6g}" for v in np.diag(I))
            return f'<inertial pos="{pos}" mass="{self.m:.6g}" diaginertia="{d}"/>'
        f = " ".join(f"{v:.6g}" for v in (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2]))
        return f'<inertial pos="{pos}" mass="{self.m:.6g}" fullinertia="{f}"/>'


def point(m: float) -> Inertial:
    """A small solid sphere of mass m at the frame origin (intermediate link)."""
    return Inertial(m, np.zeros(3), np.eye(3) * 0.4 * m * LINK_R**2)


def along_z(seg: Seg, top: float, cm_down: float) -> Inertial:
    """Segment whose proximal end is at z = top, CM cm_down below it."""
    return Inertial(seg.m, np.array([0.0, 0.0, top - cm_down]), seg_inertia(seg))


def v(*xs: float) -> str:
    return " ".join(f"{x:.6g}" if abs(x) > 1e-12 else "0" for x in xs)


def joint(name: str, axis: str, lo: float, hi: float, arm: float) -> str:
    return (f'<joint name="{name}" type="hinge" axis="{axis}" limited="true" '
            f'range="{lo:g} {hi:g}" armature="{arm:g}" damping="{DAMPING:g}"/>')


AX = {"yaw": "0 0 1", "roll": "1 0 0", "pitch": "0 1 0"}
# name suffix -> (axis, range left side, torque limit). Right side mirrors roll/yaw ranges.
LEG = [("hip_yaw", "yaw", (-0.6, 0.6), 100), ("hip_roll", "roll", (-0.4, 0.8), 100),
       ("hip_pitch", "pitch", (-2.0, 0.5), 300), ("knee", "pitch", (0.0, 2.3), 300),
       # ankle dorsiflexion -0.8 rad (45.8 deg): the weight-bearing lunge test, mean + 1 SD
       # (Calatayud et al. 2015; docs/robot.md)
       ("ankle_pitch", "pitch", (-0.8, 1.0), 200), ("ankle_roll", "roll", (-0.4, 0.4), 100)]
WAIST = [("waist_pitch", "pitch", (-0.5, 1.2), 150), ("waist_yaw", "yaw", (-0.8, 0.8), 150)]
ARM = [("shoulder_pitch", "pitch", (-3.1, 1.0), 100), ("shoulder_roll", "roll", (-0.3, 2.8), 100),
       ("shoulder_yaw", "yaw", (-1.5, 1.5), 100), ("elbow", "pitch", (-2.4, 0.0), 60)]


def mirrored(kind: str, rng: tuple[float, float], side: str) -> tuple[float, float]:
    if side == "r" and kind in ("roll", "yaw"):
        return (-rng[1], -rng[0])
    return rng


def capsule(a: np.ndarray, b: np.ndarray, r: float, rgba: str = "0.7 0.7 0.75 1") -> str:
    return (f'<geom class="visual" type="capsule" fromto="{v(*a, *b)}" size="{r:g}" '
            f'rgba="{rgba}"/>')


def build() -> tuple[str, list[tuple[str, float]]]:
    """Return the MJCF text and the list of (joint, torque limit)."""
    z0 = np.zeros(3)
    ez = np.array([0.0, 0.0, 1.0])
    torques: list[tuple[str, float]] = []
    lines: list[str] = []

    def j(name: str, kind: str, rng: tuple[float, float], tau: float, group: str) -> str:
        torques.append((name, tau))
        return joint(name, AX[kind], rng[0], rng[1], ARMATURE[group])

    # Pelvis (lower trunk): frame at MIDH, OMPH above; waist link taken out of it.
    lt_L = LOWT.L
    pelvis = along_z(LOWT, lt_L, LOWT.cm_pct / 100 * lt_L)
    waist_link = point(LINK_M["waist"]).moved(lt_L * ez)
    pelvis_rest = pelvis - waist_link
    hip_z_world = ANKLE_H + SHANK.L + THIGH.L

    # Torso frame at OMPH: middle trunk + upper trunk + head.
    mt, ut, hd = MIDT.L, UPT.L, HEAD.L
    vert = mt + ut + hd
    torso = (along_z(MIDT, mt, MIDT.cm_pct / 100 * mt)
             + along_z(UPT, mt + ut, UPT.cm_pct / 100 * ut)
             + along_z(HEAD, vert, HEAD.cm_pct / 100 * hd))
    sjc_z = vert - SJC_BELOW_VERTEX

    # Legs
    thigh = along_z(THIGH, 0.0, THIGH.cm_pct / 100 * THIGH.L)
    thigh_rest = thigh - point(LINK_M["hip"]) - point(LINK_M["hip"])
    shank = along_z(SHANK, 0.0, SHANK.cm_pct / 100 * SHANK.L)
    shank_rest = shank - point(LINK_M["ankle"]).moved(-SHANK.L * ez)
    foot_c = np.array([HEEL_BACK_X + FOOT.cm_pct / 100 * FOOT.L, 0.0, -ANKLE_H / 2])
    foot = Inertial(FOOT.m, foot_c, seg_inertia(FOOT, along="x"))
    sph_z = -(ANKLE_H - SPHERE_R)

    # Arms
    uarm = along_z(UARM, 0.0, UARM.cm_pct / 100 * UARM.L)
    uarm_rest = uarm - point(LINK_M["shoulder"]) - point(LINK_M["shoulder"])
    farm = (along_z(FARM, 0.0, FARM.cm_pct / 100 * FARM.L)
            + along_z(HAND, -FARM.L, HAND.cm_pct / 100 * HAND.L))

    def leg(side: str, y: float) -> list[str]:
        n = [f"{side}_{x[0]}" for x in LEG]
        rng = [mirrored(x[1], x[2], side) for x in LEG]
        tau = [x[3] for x in LEG]
        kinds = [x[1] for x in LEG]
        sl, f = SHANK.L, THIGH.L
        return [
            f'<body name="{side}_hip_yaw_link" pos="{v(0, y, 0)}">',
            j(n[0], kinds[0], rng[0], tau[0], "leg"), point(LINK_M["hip"]).xml(),
            f'<body name="{side}_hip_roll_link" pos="0 0 0">',
            j(n[1], kinds[1], rng[1], tau[1], "leg"), point(LINK_M["hip"]).xml(),
            f'<body name="{side}_thigh" pos="0 0 0">',
            j(n[2], kinds[2], rng[2], tau[2], "leg"), thigh_rest.xml(),
            capsule(z0, -f * ez + 0.0, 0.06),
            f'<body name="{side}_shank" pos="{v(0, 0, -f)}">',
            j(n[3], kinds[3], rng[3], tau[3], "leg"), shank_rest.xml(),
            capsule(z0, -sl * ez, 0.045),
            f'<body name="{side}_ankle_link" pos="{v(0, 0, -sl)}">',
            j(n[4], kinds[4], rng[4], tau[4], "leg"), point(LINK_M["ankle"]).xml(),
            f'<body name="{side}_foot" pos="0 0 0">',
            j(n[5], kinds[5], rng[5], tau[5], "leg"), foot.xml(),
            capsule(np.array([HEEL_BACK_X + 0.02, 0, sph_z + 0.005]),
                    np.array([HEEL_BACK_X + FOOT.L - 0.02, 0, sph_z + 0.005]), 0.025),
            f'<geom name="{side}_heel" class="contact" pos="{v(HEEL_X, 0, sph_z)}"/>',
            f'<geom name="{side}_toe" class="contact" pos="{v(TOE_X, 0, sph_z)}"/>',
            f'<site name="{side}_heel" pos="{v(HEEL_X, 0, sph_z)}" size="0.005"/>',
            f'<site name="{side}_toe" pos="{v(TOE_X, 0, sph_z)}" size="0.005"/>',
            "</body>", "</body>", "</body>", "</body>", "</body>", "</body>",
        ]

    def arm(side: str, y: float) -> list[str]:
        n = [f"{side}_{x[0]}" for x in ARM]
        rng = [mirrored(x[1], x[2], side) for x in ARM]
        kinds = [x[1] for x in ARM]
        tau = [x[3] for x in ARM]
        ua, fa = UARM.L, FARM.L
        return [
            f'<body name="{side}_shoulder_pitch_link" pos="{v(0, y, sjc_z)}">',
            j(n[0], kinds[0], rng[0], tau[0], "arm"), point(LINK_M["shoulder"]).xml(),
            f'<body name="{side}_shoulder_roll_link" pos="0 0 0">',
            j(n[1], kinds[1], rng[1], tau[1], "arm"), point(LINK_M["shoulder"]).xml(),
            f'<body name="{side}_upper_arm" pos="0 0 0">',
            j(n[2], kinds[2], rng[2], tau[2], "arm"), uarm_rest.xml(),
            capsule(z0, -ua * ez, 0.04),
            f'<body name="{side}_forearm" pos="{v(0, 0, -ua)}">',
            j(n[3], kinds[3], rng[3], tau[3], "arm"), farm.xml(),
            capsule(z0, -fa * ez, 0.035),
            capsule(-fa * ez, -(fa + HAND.L) * ez, 0.03),
            "</body>", "</body>", "</body>", "</body>",
        ]

    torso_w = 0.16
    lines += [
        f'<body name="pelvis" pos="{v(0, 0, hip_z_world)}">',
        '<freejoint name="root"/>', pelvis_rest.xml(),
        capsule(np.array([0, -HIP_Y, 0.0]), np.array([0, HIP_Y, 0.0]), 0.08),
        *leg("l", HIP_Y), *leg("r", -HIP_Y),
        f'<body name="waist_link" pos="{v(0, 0, lt_L)}">',
        j("waist_pitch", "pitch", WAIST[0][2], WAIST[0][3], "waist"), waist_link.moved(
            -lt_L * ez).xml(),
        '<body name="torso" pos="0 0 0">',
        j("waist_yaw", "yaw", WAIST[1][2], WAIST[1][3], "waist"), torso.xml(),
        capsule(np.array([0, 0, 0.05]), np.array([0, 0, mt + ut - 0.10]), torso_w),
        capsule(np.array([0, -SHOULDER_Y, sjc_z]), np.array([0, SHOULDER_Y, sjc_z]), 0.05),
        f'<geom class="visual" type="sphere" pos="{v(0, 0, vert - 0.11)}" size="0.11" '
        'rgba="0.8 0.7 0.6 1"/>',
        f'<site name="head_top" pos="{v(0, 0, vert)}" size="0.005"/>',
        *arm("l", SHOULDER_Y), *arm("r", -SHOULDER_Y),
        "</body>", "</body>", "</body>",
    ]
    return "\n".join(lines), torques


def indent(body: str, base: int) -> str:
    out, depth = [], base
    for ln in body.splitlines():
        if ln.startswith("</"):
            depth -= 1
        out.append("  " * depth + ln)
        if ln.startswith("<body"):
            depth += 1
    return "\n".join(out)


def _scale(height: float, mass: float) -> None:
    """Set the stature and mass and everything derived from them (module constants)."""
    global H, MASS, S, ANKLE_H, SJC_BELOW_VERTEX, SHOULDER_Y
    H, MASS, S = height, mass, height / 1.741
    ANKLE_H, SJC_BELOW_VERTEX = 0.039 * H, 0.182 * H
    SHOULDER_Y = 0.259 * H / 2 - 0.035


def _rename(xml: str, pairs: list[str]) -> str:
    """Rename joints, sites, geoms and actuators: each pair ``old=new`` on name prefixes."""
    for pair in pairs:
        old, new = pair.split("=")
        xml = re.sub(rf'\b(name|joint)="{re.escape(old)}', rf'\1="{new}', xml)
    return xml


def main() -> None:
    ap = argparse.ArgumentParser(description="Generate the humanoid MJCF.")
    ap.add_argument("--height", type=float, default=1.70, help="stature [m]")
    ap.add_argument("--mass", type=float, default=60.0, help="mass [kg]")
    ap.add_argument("--name", default="wathlete", help="MuJoCo model name")
    ap.add_argument("--rename", nargs="*", default=[], help="old=new name prefixes")
    ap.add_argument("--ankle-dorsiflexion", type=float, default=LEG[4][2][0],
                    help="ankle pitch range limit on the dorsiflexion side [rad]")
    ap.add_argument("--out", type=Path, default=OUT)
    args = ap.parse_args()
    _scale(args.height, args.mass)
    LEG[4] = (LEG[4][0], LEG[4][1], (args.ankle_dorsiflexion, LEG[4][2][1]), LEG[4][3])
    xml = _rename(_xml(args.name), args.rename)
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(xml, encoding="utf-8")


def _xml(name: str) -> str:
    body, torques = build()
    acts = "\n".join(
        f'    <position name="{n}" joint="{n}" kp="{KP:g}" forcelimited="true" '
        f'forcerange="{-t:g} {t:g}"/>' for n, t in torques)
    return f"""<!-- WATHLETE-1-class humanoid: {H:.2f} m, {MASS:g} kg, de Leva (1996) male segments.
     Generated by tools/make_wathlete.py; see docs/robot.md for every number. -->
<mujoco model="{name}">
  <compiler angle="radian" inertiafromgeom="false" autolimits="true"/>
  <option timestep="0.0005" integrator="implicitfast"/>
  <visual>
    <global offwidth="1280" offheight="720"/>
  </visual>
  <default>
    <geom contype="0" conaffinity="0"/>
    <default class="visual">
      <geom contype="0" conaffinity="0" group="1" density="0"/>
    </default>
    <default class="contact">
      <geom type="sphere" size="{SPHERE_R:g}" contype="1" conaffinity="1" condim="3"
            friction="1.0 0.005 0.0001" solref="0.01 1" solimp="0.9 0.95 0.001 0.5 2"
            rgba="0.15 0.15 0.15 1" group="2"/>
    </default>
  </default>
  <worldbody>
    <light name="sun" pos="0 -2 4" dir="0 0.4 -1" directional="true"/>
    <geom name="floor" type="plane" size="10 10 0.1" contype="1" conaffinity="1"
          friction="1.0 0.005 0.0001" rgba="0.85 0.85 0.8 1"/>
    <camera name="side" mode="fixed" pos="0.3 -4.0 1.0" xyaxes="1 0 0 0 0 1" fovy="45"/>
{indent(body, 2)}
  </worldbody>
  <actuator>
{acts}
  </actuator>
</mujoco>
"""


if __name__ == "__main__":
    main()
