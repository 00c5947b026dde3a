"""Contact forces on the four foot spheres, in the world frame."""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.sim.setup import SimModel

FloatArray = npt.NDArray[np.float64]


def sphere_forces(sm: SimModel, data: mujoco.MjData, out: FloatArray,
                  buf: FloatArray) -> bool:
    """Sum the ground reaction force on each foot sphere into ``out`` (4, 3), world frame [N].

    Uses ``mj_contactForce`` (contact frame: normal first) rotated to the world; the sign is
    flipped when the sphere is ``geom1`` so that ``out`` is the force *on* the sphere.

    Args:
        sm: The simulation model (geom -> sphere map).
        data: MuJoCo data after the constraint solve of the current step.
        out: (4, 3) array, overwritten.
        buf: (6,) scratch array for ``mj_contactForce``.

    Returns:
        True when some contact is not between a foot sphere and the ground (a fall).
    """
    out[:] = 0.0
    ncon = data.ncon
    if ncon == 0:
        return False
    other = False
    geoms = data.contact.geom[:ncon]
    frames = data.contact.frame[:ncon]
    for c in range(ncon):
        g1, g2 = int(geoms[c, 0]), int(geoms[c, 1])
        if sm.is_ground_geom[g1] and sm.sphere_of_geom[g2] >= 0:
            k, sign = int(sm.sphere_of_geom[g2]), 1.0
        elif sm.is_ground_geom[g2] and sm.sphere_of_geom[g1] >= 0:
            k, sign = int(sm.sphere_of_geom[g1]), -1.0
        else:
            other = True
            continue
        mujoco.mj_contactForce(sm.model, data, c, buf)
        out[k] += sign * (frames[c].reshape(3, 3).T @ buf[:3])
    return other
