"""The foot model: the named contact points of both feet, each a colliding sphere on a site.

A spec names any number of contact points per foot (``[sites]`` or ``[contacts]``), the same
names on both feet, and says which of them stay on the floor on the tiptoe
(`jumpgen.robot.spec.RobotSpec.tiptoe_points`); the others are raised. `foot_model` finds
each point's site and sphere geom once per model; the planner (the stance height, the pivot
of the toe task), the inverse dynamics (one force per point), the simulation (which geom
carries which load), the results (one column per point) and the report (the force arrows)
read the points from it, in one order: for each name in spec order, left then right.
"""

from __future__ import annotations

from collections.abc import Collection
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.errors import RobotSpecError
from jumpgen.robot.spec import SIDES, RobotSpec

SITE_MATCH_TOL_M = 1e-9
"""A sphere belongs to a site when its centre is this close to the site [m]."""


@dataclass(frozen=True)
class FootContact:
    """One foot contact point: a colliding sphere geom centred on a spec site.

    Attributes:
        name: The point's name, the same on both feet (e.g. ``"toe"``).
        side: ``"left"`` or ``"right"``.
        site: The MuJoCo site name (the sphere's centre; a Pinocchio frame of that name).
        site_id: The MuJoCo site id.
        geom_id: The MuJoCo id of the sphere geom.
        radius_m: The sphere radius [m].
        stays_on_tiptoe: Whether the point stays on the floor on the tiptoe (else raised).
    """

    name: str
    side: str
    site: str
    site_id: int
    geom_id: int
    radius_m: float
    stays_on_tiptoe: bool


@dataclass(frozen=True)
class FootModel:
    """The contact points of both feet, in order: each name in spec order, left then right.

    Attributes:
        points: The points in that order (the default robot: l_toe, r_toe, l_heel, r_heel).
    """

    points: tuple[FootContact, ...]

    def __len__(self) -> int:
        """Number of contact points of both feet."""
        return len(self.points)

    @property
    def names(self) -> tuple[str, ...]:
        """The point names (per foot), in spec order."""
        return tuple(dict.fromkeys(p.name for p in self.points))

    @property
    def tiptoe_names(self) -> tuple[str, ...]:
        """The names of the points that stay on the floor on the tiptoe, in spec order."""
        return tuple(dict.fromkeys(p.name for p in self.points if p.stays_on_tiptoe))

    @property
    def raised_names(self) -> tuple[str, ...]:
        """The names of the points the tiptoe raises, in spec order."""
        return tuple(n for n in self.names if n not in self.tiptoe_names)

    @property
    def sites(self) -> tuple[str, ...]:
        """The site names of every point, in model order."""
        return tuple(p.site for p in self.points)

    @property
    def raised_sites(self) -> tuple[str, ...]:
        """The sites of the points the tiptoe raises (both feet), in model order."""
        return tuple(p.site for p in self.points if not p.stays_on_tiptoe)

    @property
    def radius_m(self) -> float:
        """The radius of every contact sphere [m] (one radius, checked)."""
        return self.points[0].radius_m

    @property
    def stays_on_tiptoe(self) -> npt.NDArray[np.bool_]:
        """(n_points,) bool: each point's `FootContact.stays_on_tiptoe`, in model order."""
        return np.array([p.stays_on_tiptoe for p in self.points], dtype=bool)

    def of_side(self, side: str) -> tuple[FootContact, ...]:
        """The points of one foot (``"left"`` / ``"right"``), in spec order."""
        return tuple(p for p in self.points if p.side == side)

    def index(self, name: str, side: str) -> int:
        """Position of a point in `points` (and in every per-point array).

        Raises:
            KeyError: No such point.
        """
        for k, p in enumerate(self.points):
            if p.name == name and p.side == side:
                return k
        raise KeyError(f"no contact point {name!r} on the {side} foot; points: {self.names}")

    def mask(self, names: Collection[str]) -> npt.NDArray[np.bool_]:
        """(n_points,) bool: which points (both feet) carry one of `names`."""
        return np.array([p.name in names for p in self.points], dtype=bool)

    def side_mask(self, side: str) -> npt.NDArray[np.bool_]:
        """(n_points,) bool: which points are on one foot (``"left"`` / ``"right"``)."""
        return np.array([p.side == side for p in self.points], dtype=bool)


def _sphere_geom(spec: RobotSpec, model: mujoco.MjModel, site_id: int) -> int:
    body = model.site_bodyid[site_id]
    for g in range(model.ngeom):
        if (
            model.geom_bodyid[g] == body
            and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_SPHERE
            and (model.geom_contype[g] or model.geom_conaffinity[g])
            and np.linalg.norm(model.geom_pos[g] - model.site_pos[site_id]) < SITE_MATCH_TOL_M
        ):
            return g
    raise RobotSpecError(
        f"MJCF {spec.mjcf_path}: site {model.site(site_id).name!r} has no colliding sphere geom "
        "centred on it"
    )


def foot_model(spec: RobotSpec, model: mujoco.MjModel) -> FootModel:
    """The spec's contact points with their spheres in `model`, all of one radius.

    Raises:
        RobotSpecError: A site has no colliding sphere centred on it, or the radii differ.
    """
    points = []
    for name, pair in spec.sites.items():
        for side in SIDES:
            site = getattr(pair, side)
            sid = int(model.site(site).id)
            gid = _sphere_geom(spec, model, sid)
            radius = round(float(model.geom_size[gid, 0]), 12)
            stays = name in spec.tiptoe_points
            points.append(FootContact(name, side, site, sid, gid, radius, stays))
    radii = {p.radius_m for p in points}
    if len(radii) != 1:
        raise RobotSpecError(f"MJCF {spec.mjcf_path}: contact spheres differ in radius {radii}")
    return FootModel(tuple(points))


__all__ = ["FootContact", "FootModel", "foot_model"]
