"""Physically invalid link inertias of a maker's URDF: found, reported, repaired on request.

A rigid body's rotational inertia about its COM has principal moments (eigenvalues) that are
not negative and satisfy the triangle inequality ``A + B >= C``. Makers' files break both
(iCub's ``l_ankle_2``: eigenvalues −1.4e-20, 0, 1.4e-20 kg·m²; Romeo's ``RShoulderYawLink``:
A + B < C), which MuJoCo refuses and Pinocchio accepts without a word. jumpgen refuses them
too, in one line naming the link, unless the spec asks for the repair
(``[model] balance_inertia = true``): every invalid inertia is then replaced by the isotropic
one with the same trace (each principal moment the mean of the three, MuJoCo's
``balanceinertia`` rule; a point mass on a moving link, which MuJoCo cannot simulate, gets a
1 mm radius of gyration), in the URDF text that *both* Pinocchio and MuJoCo read, so the two
models stay one robot (mass and COM are untouched).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import numpy.typing as npt

from jumpgen.errors import RobotSpecError

FloatArray = npt.NDArray[np.float64]

TRIANGLE_RTOL = 1e-12
"""``A + B >= C`` is checked to this fraction of the trace (rounding of the eigenvalues)."""
INERTIA_KEYS: tuple[str, ...] = ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
INERTIA_NOISE_KGM2 = 1e-12
"""Principal moments all below this [kg·m²] are none at all (rounding noise: iCub's
``r_hip_2`` has −5.4e-20, −5.4e-20, 0 kg·m²)."""
POINT_MASS_GYRATION_M = 1e-3
"""The radius of gyration [m] a repaired point mass on a moving link is given (principal
moments ``mass * 1e-6 m²``): MuJoCo cannot simulate a moving body without rotational inertia."""


@dataclass(frozen=True)
class InertiaProblem:
    """One link whose inertia is physically invalid.

    Attributes:
        link: The URDF link name.
        principal_kgm2: Its principal moments, ascending [kg·m²].
        what: What is wrong (``"a negative principal moment"``, ``"A + B < C"``).
    """

    link: str
    principal_kgm2: tuple[float, float, float]
    what: str

    def describe(self) -> str:
        """One phrase: the link, what is wrong and its principal moments."""
        moments = ", ".join(f"{v:.3g}" for v in self.principal_kgm2)
        return f"link {self.link!r}: {self.what} (principal moments {moments} kg·m²)"


def _matrix(inertia: ET.Element, where: str) -> FloatArray:
    try:
        v = {k: float(inertia.get(k, "0")) for k in INERTIA_KEYS}
    except ValueError:
        raise RobotSpecError(f"{where}: <inertia> values are not numbers") from None
    return np.array(
        [
            [v["ixx"], v["ixy"], v["ixz"]],
            [v["ixy"], v["iyy"], v["iyz"]],
            [v["ixz"], v["iyz"], v["izz"]],
        ]
    )


def inertia_problem(
    link: str, matrix: FloatArray, mass_kg: float = 0.0, moving: bool = False
) -> InertiaProblem | None:
    """What is physically wrong with a link's inertia matrix about its COM, or None.

    With off-diagonal terms the principal moments are the eigenvalues; a diagonal matrix is
    read exactly (a flat plate's ``A + B = C`` holds). A point mass (no principal moment
    above `INERTIA_NOISE_KGM2`) is wrong only on a link a joint moves: MuJoCo cannot
    simulate it there.
    """
    diagonal = not np.any(matrix - np.diag(np.diag(matrix)))
    moments = np.sort(np.diag(matrix) if diagonal else np.linalg.eigvalsh(matrix))
    principal = (float(moments[0]), float(moments[1]), float(moments[2]))
    if moments[0] < 0:
        return InertiaProblem(link, principal, "a negative principal moment")
    if moving and mass_kg > 0 and moments[2] < INERTIA_NOISE_KGM2:
        return InertiaProblem(
            link, principal, f"a point mass ({mass_kg:g} kg) without rotational inertia"
        )
    tolerance = 0.0 if diagonal else TRIANGLE_RTOL * float(np.sum(moments))
    if moments[0] + moments[1] < moments[2] - tolerance:
        return InertiaProblem(link, principal, "principal moments break A + B >= C")
    return None


@dataclass(frozen=True)
class _Inertial:
    link: str
    element: ET.Element
    matrix: FloatArray
    mass_kg: float
    moving: bool

    def problem(self) -> InertiaProblem | None:
        return inertia_problem(self.link, self.matrix, self.mass_kg, self.moving)


def _mass(inertial: ET.Element, where: str) -> float:
    mass = inertial.find("mass")
    try:
        return 0.0 if mass is None else float(mass.get("value", "0"))
    except ValueError:
        raise RobotSpecError(f"{where}: <mass value> is not a number") from None


def _inertials(root: ET.Element, where: str) -> list[_Inertial]:
    moved = {
        child.get("link", "")
        for joint in root.findall("joint")
        if joint.get("type") in ("revolute", "continuous", "prismatic")
        and (child := joint.find("child")) is not None
    }
    out = []
    for link in root.findall("link"):
        inertial = link.find("inertial")
        inertia = None if inertial is None else inertial.find("inertia")
        if inertial is not None and inertia is not None:
            name = link.get("name", "")
            here = f"{where}: link {name!r}"
            out.append(
                _Inertial(
                    name, inertia, _matrix(inertia, here), _mass(inertial, here), name in moved
                )
            )
    return out


def inertia_problems(root: ET.Element, where: str) -> tuple[InertiaProblem, ...]:
    """Every link of a URDF tree whose ``<inertial>`` is physically invalid, in file order."""
    found = (item.problem() for item in _inertials(root, where))
    return tuple(p for p in found if p is not None)


def balance_inertias(root: ET.Element, where: str) -> tuple[InertiaProblem, ...]:
    """Replace every invalid inertia of a URDF tree (in place) by its isotropic mean.

    Returns:
        The problems repaired (empty when every inertia was valid).

    Raises:
        RobotSpecError: An invalid inertia has a negative trace (no mean to keep).
    """
    repaired = []
    for item in _inertials(root, where):
        problem = item.problem()
        if problem is None:
            continue
        mean = float(np.trace(item.matrix)) / 3.0
        if abs(mean) < INERTIA_NOISE_KGM2:  # none at all: a point mass
            mean = item.mass_kg * POINT_MASS_GYRATION_M**2 if item.moving else 0.0
        if mean < 0:
            raise RobotSpecError(
                f"{where}: {problem.describe()}; its trace is negative, so balance_inertia "
                "cannot repair it: correct the link's <inertia> in the file"
            )
        for key in INERTIA_KEYS:
            item.element.set(key, repr(mean) if key in ("ixx", "iyy", "izz") else "0")
        repaired.append(problem)
    return tuple(repaired)


def check_inertias(root: ET.Element, urdf: Path, balance: bool) -> tuple[InertiaProblem, ...]:
    """Repair the URDF tree's invalid inertias if `balance`, else raise on the first.

    Returns:
        The problems repaired (empty without `balance`).

    Raises:
        RobotSpecError: One line naming the first invalid link (and how many others), what
            is wrong and the key that repairs it.
    """
    where = f"URDF {urdf}"
    if balance:
        return balance_inertias(root, where)
    problems = inertia_problems(root, where)
    if problems:
        others = len(problems) - 1
        more = f" (and {others} other link{'s' if others > 1 else ''})" if others else ""
        raise RobotSpecError(
            f"{where}: {problems[0].describe()}{more}: a physically invalid inertia; to "
            "replace it by the mean of its principal moments in both models, set "
            "[model] balance_inertia = true in the spec (robot init --balance-inertia)"
        )
    return ()


__all__ = [
    "InertiaProblem",
    "balance_inertias",
    "check_inertias",
    "inertia_problem",
    "inertia_problems",
]
