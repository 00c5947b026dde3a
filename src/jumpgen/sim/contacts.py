"""Contact forces on the four foot spheres: logged raw per sample, resolved vectorised."""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.sim.setup import SimModel

FloatArray = npt.NDArray[np.float64]
MAX_CONTACTS = 16


class ContactLog:
    """Per-sample raw contacts (geoms, frame, ``mj_contactForce``), cheap inside the loop.

    The per-sphere world forces are computed afterwards for all samples at once
    (`sphere_forces`): contact-frame force (normal first) rotated to the world by the contact
    frame, sign flipped when the sphere is ``geom1``, so each is the force *on* the sphere.
    """

    def __init__(self, sm: SimModel, capacity: int) -> None:
        self._sm = sm
        ng = sm.model.ngeom
        allowed = np.zeros((ng, ng), dtype=bool)
        ground = np.flatnonzero(sm.is_ground_geom)
        spheres = np.flatnonzero(sm.sphere_of_geom >= 0)
        allowed[np.ix_(ground, spheres)] = True
        allowed[np.ix_(spheres, ground)] = True
        self._allowed = allowed
        self.count = np.zeros(capacity, dtype=np.int64)
        self.geom = np.zeros((capacity, MAX_CONTACTS, 2), dtype=np.int64)
        self.frame = np.zeros((capacity, MAX_CONTACTS, 9))
        self.force = np.zeros((capacity, MAX_CONTACTS, 6))

    def record(self, data: mujoco.MjData, i: int) -> tuple[float, bool]:
        """Log the contacts of sample `i` (after the constraint solve).

        Returns:
            The summed contact normal force [N] and whether some contact is not between a
            foot sphere and the ground (a fall; such contacts beyond `MAX_CONTACTS` count too).
        """
        ncon = int(data.ncon)
        if ncon == 0:
            self.count[i] = 0
            return 0.0, False
        n = min(ncon, MAX_CONTACTS)
        self.count[i] = n
        geoms = data.contact.geom[:n]
        self.geom[i, :n] = geoms
        self.frame[i, :n] = data.contact.frame[:n]
        force = self.force[i]
        model = self._sm.model
        for c in range(n):
            mujoco.mj_contactForce(model, data, c, force[c])
        other = ncon > n or not bool(self._allowed[geoms[:, 0], geoms[:, 1]].all())
        return float(force[:n, 0].sum()), other

    def sphere_forces(self, n: int) -> FloatArray:
        """Return the (n, 4, 3) world forces on the spheres of the first `n` samples [N]."""
        sm = self._sm
        geom = self.geom[:n]
        valid = np.arange(MAX_CONTACTS)[None, :] < self.count[:n, None]
        s1, s2 = sm.sphere_of_geom[geom[..., 0]], sm.sphere_of_geom[geom[..., 1]]
        first = valid & sm.is_ground_geom[geom[..., 0]] & (s2 >= 0)
        second = valid & sm.is_ground_geom[geom[..., 1]] & (s1 >= 0)
        frames = self.frame[:n].reshape(n, MAX_CONTACTS, 3, 3)
        world = np.einsum("ncji,ncj->nci", frames, self.force[:n, :, :3])
        sign = np.where(first, 1.0, np.where(second, -1.0, 0.0))[..., None]
        sphere = np.where(first, s2, np.where(second, s1, 0))
        out = np.zeros((n, len(sm.sphere_site_ids), 3))
        rows = np.broadcast_to(np.arange(n)[:, None], sphere.shape)
        np.add.at(out, (rows, sphere), world * sign)
        return out
