"""Preallocated raw recording of the MuJoCo state at the trajectory's rate."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.sim.contacts import ContactLog
from jumpgen.sim.setup import SimModel

FloatArray = npt.NDArray[np.float64]


class Recorder:
    """Raw arrays of one run, filled in two halves per recorded physics step.

    `record_state` is called after ``mj_step1`` (positions, velocities and everything derived
    from them at time t_k); `record_forces` after ``mj_step2`` (actuator and contact forces
    computed from the same state and the control of step k). Both halves thus describe the
    same instant, before the integration to t_k + dt.

    Attributes:
        n: Number of complete samples recorded.
    """

    def __init__(self, sm: SimModel, capacity: int) -> None:
        m = sm.model
        self._sm = sm
        self.n = 0
        self.t = np.zeros(capacity)
        self.qpos = np.zeros((capacity, m.nq))
        self.qvel = np.zeros((capacity, m.nv))
        self.act_force = np.zeros((capacity, m.nu))
        self.com = np.zeros((capacity, 3))
        self.com_vel = np.zeros((capacity, 3))
        self.angmom = np.zeros((capacity, 3))
        self.site_pos = np.zeros((capacity, len(sm.sphere_site_ids), 3))
        self.trunk_xmat = np.zeros((capacity, 9))
        self.base_xmat = np.zeros((capacity, 9))
        self.other_contact = np.zeros(capacity, dtype=bool)
        self.normal_force = np.zeros(capacity)
        self.contacts = ContactLog(sm, capacity)

    def record_state(self, data: mujoco.MjData, t: float) -> None:
        """Record the state half of sample `n` (call after ``mj_step1``)."""
        sm, i = self._sm, self.n
        mujoco.mj_subtreeVel(sm.model, data)
        self.t[i] = t
        self.qpos[i] = data.qpos
        self.qvel[i] = data.qvel
        self.com[i] = data.subtree_com[sm.root_body]
        self.com_vel[i] = data.subtree_linvel[sm.root_body]
        self.angmom[i] = data.subtree_angmom[sm.root_body]
        self.site_pos[i] = data.site_xpos[sm.sphere_site_ids]
        self.trunk_xmat[i] = data.xmat[sm.trunk_body]
        self.base_xmat[i] = data.xmat[sm.root_body]

    def record_forces(self, data: mujoco.MjData) -> None:
        """Record the force half of sample `n` and complete it (call after ``mj_step2``)."""
        i = self.n
        self.act_force[i] = data.actuator_force
        self.normal_force[i], self.other_contact[i] = self.contacts.record(data, i)
        self.n = i + 1

    def normal_force_n(self, i: int) -> float:
        """Total normal (world z) force on the foot spheres at sample `i` [N]."""
        return float(self.normal_force[i])

    def sphere_forces(self) -> FloatArray:
        """Return the (n, 4, 3) world forces on the foot spheres of all samples [N]."""
        return self.contacts.sphere_forces(self.n)

    def trunk_tilt_rad(self, i: int) -> float:
        """Angle between the trunk's z axis and the world vertical at sample `i` [rad]."""
        return math.acos(max(-1.0, min(1.0, float(self.trunk_xmat[i, 8]))))
