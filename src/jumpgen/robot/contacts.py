"""The contact spheres of the feet: one colliding sphere geom centred on each toe/heel site.

Found once per model (`contact_spheres`) and used by the planner (the stance height), the
simulation (which geom carries which load) and the report (the force arrows).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from jumpgen.errors import RobotSpecError
from jumpgen.robot.spec import RobotSpec

SPHERE_ORDER: tuple[tuple[str, str], ...] = (
    ("toe", "left"),
    ("toe", "right"),
    ("heel", "left"),
    ("heel", "right"),
)
"""Contact spheres in table order: l_toe, r_toe, l_heel, r_heel (site key, side)."""
SITE_MATCH_TOL_M = 1e-9
"""A sphere belongs to a site when its centre is this close to the site [m]."""


@dataclass(frozen=True)
class ContactSphere:
    """One foot contact: a colliding sphere geom centred on a spec site.

    Attributes:
        key: ``"toe"`` or ``"heel"``.
        side: ``"left"`` or ``"right"``.
        site: The site name (the sphere's centre).
        site_id: The MuJoCo site id.
        geom_id: The MuJoCo id of the sphere geom.
        radius_m: The sphere radius [m].
    """

    key: str
    side: str
    site: str
    site_id: int
    geom_id: int
    radius_m: float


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


def contact_spheres(spec: RobotSpec, model: mujoco.MjModel) -> tuple[ContactSphere, ...]:
    """The four foot contact spheres in `SPHERE_ORDER`, all of one radius.

    Raises:
        RobotSpecError: A site has no colliding sphere centred on it, or the radii differ.
    """
    spheres = []
    for key, side in SPHERE_ORDER:
        site = getattr(spec.sites[key], side)
        sid = int(model.site(site).id)
        gid = _sphere_geom(spec, model, sid)
        radius = round(float(model.geom_size[gid, 0]), 12)
        spheres.append(ContactSphere(key, side, site, sid, gid, radius))
    radii = {s.radius_m for s in spheres}
    if len(radii) != 1:
        raise RobotSpecError(f"MJCF {spec.mjcf_path}: contact spheres differ in radius {radii}")
    return tuple(spheres)
