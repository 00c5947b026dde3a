"""Contact forces on the four foot spheres: logged raw per sample, resolved vectorised."""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.sim.setup import SimModel

FloatArray = npt.NDArray[np.float64]
MAX_CONTACTS = 16


class ContactLog:
    """Per-sample raw contacts (count, geoms, frame, ``mj_contactForce``), cheap in the loop.

    What the status rules read (total normal force, foreign contacts) is computed afterwards a
    block of samples at a time (`summary`), the per-sphere world forces for all samples at
    once (`sphere_forces`): contact-frame force (normal first) rotated to the world by the contact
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
        self.ncon = np.zeros(capacity, dtype=np.int64)
        self.geom = np.zeros((capacity, MAX_CONTACTS, 2), dtype=np.int64)
        self.frame = np.zeros((capacity, MAX_CONTACTS, 9))
        self.force = np.zeros((capacity, MAX_CONTACTS, 6))

    def record(self, data: mujoco.MjData, i: int) -> None:
        """Log the contacts of sample `i` (after the constraint solve).

        Beyond `MAX_CONTACTS` only the count is kept (`summary` calls such a sample a
        contact other than a sphere's).
        """
        ncon = data.ncon
        self.ncon[i] = ncon
        if ncon == 0:
            return
        n = min(ncon, MAX_CONTACTS)
        contact = data.contact
        self.geom[i, :n] = contact.geom[:n]
        self.frame[i, :n] = contact.frame[:n]
        force, model = self.force[i], self._sm.model
        for c in range(n):
            mujoco.mj_contactForce(model, data, c, force[c])

    def summary(self, start: int, stop: int) -> tuple[FloatArray, npt.NDArray[np.bool_]]:
        """The status rules' contact inputs of samples ``start .. stop - 1``, vectorised.

        Returns:
            The summed contact normal force (the first `MAX_CONTACTS` contacts, summed in
            contact order) [N], and whether some contact is not between a foot sphere and
            the ground (a fall; contacts beyond `MAX_CONTACTS` count as such).
        """
        sl = slice(start, stop)
        count = np.minimum(self.ncon[sl], MAX_CONTACTS)
        force = self.force[sl, :, 0]
        total = np.zeros(stop - start)
        for c in range(int(count.max(initial=0))):
            total = total + force[:, c]  # the rows beyond a sample's count are zero
        geom = self.geom[sl]
        valid = np.arange(MAX_CONTACTS)[None, :] < count[:, None]
        foreign = valid & ~self._allowed[geom[..., 0], geom[..., 1]]
        other = (self.ncon[sl] > MAX_CONTACTS) | foreign.any(axis=1)
        return total, np.asarray(other)

    def sphere_forces(self, n: int) -> FloatArray:
        """Return the (n, 4, 3) world forces on the spheres of the first `n` samples [N]."""
        sm = self._sm
        geom = self.geom[:n]
        count = np.minimum(self.ncon[:n], MAX_CONTACTS)
        valid = np.arange(MAX_CONTACTS)[None, :] < count[:, None]
        s1, s2 = sm.sphere_of_geom[geom[..., 0]], sm.sphere_of_geom[geom[..., 1]]
        first = valid & sm.is_ground_geom[geom[..., 0]] & (s2 >= 0)
        second = valid & sm.is_ground_geom[geom[..., 1]] & (s1 >= 0)
        frames = self.frame[:n].reshape(n, MAX_CONTACTS, 3, 3)
        world = np.einsum("ncji,ncj->nci", frames, self.force[:n, :, :3])
        sign = np.where(first, 1.0, np.where(second, -1.0, 0.0))[..., None]
        sphere = np.where(first, s2, np.where(second, s1, 0))
        out = np.zeros((n, len(sm.sphere_site_ids), 3))
        rows, signed = np.arange(n), world * sign
        for c in range(MAX_CONTACTS):  # in contact order, each row once per slot
            out[rows, sphere[:, c]] += signed[:, c]
        return out
