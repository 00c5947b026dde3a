"""Preallocated raw recording of the MuJoCo state at the trajectory's rate.

Inside the stepping loop a recorded sample costs a few array copies from views bound once
(`Recorder.__init__`) and the contacts' raw log (`ContactLog.record`); everything derived
(the status rules' inputs, the `sim.csv` columns) is computed afterwards from these arrays,
a block of samples at a time (`Recorder.batch`) or all at once (`measured_columns`).
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.robot.trunk import tilt_from_vertical_rad
from jumpgen.sim.contacts import ContactLog
from jumpgen.sim.events import SampleBatch
from jumpgen.sim.setup import SimModel
from jumpgen.sim.stability import BADCTRL, BADQACC, unstable_reason

FloatArray = npt.NDArray[np.float64]


@dataclass(frozen=True)
class Instability:
    """The first recorded sample whose stepped state is unusable, and why.

    Attributes:
        index: Its table row (the sample is not part of the result).
        reason: Why (`jumpgen.sim.stability.unstable_reason`).
    """

    index: int
    reason: str


def base_pitch(xmat: FloatArray) -> FloatArray:
    """Base pitch about world y of each row-major rotation (n, 9) [rad]: ``atan2(R02, R22)``."""
    return np.asarray(np.arctan2(xmat[:, 2], xmat[:, 8]))


class Recorder:
    """Raw arrays of one run, filled in two halves per recorded physics step.

    `record_state` is called after ``mj_step1`` (positions, velocities and everything derived
    from them at time t_k); `record_forces` after ``mj_step2`` (actuator and contact forces
    computed from the same state and the control of step k, and the state integrated to
    t_k + dt with MuJoCo's warning counters, for the divergence rule). Both halves of the
    table describe the same instant, before the integration.

    Args:
        sm: The simulation model.
        data: The run's MuJoCo data (its arrays are bound once, as views).
        capacity: Most samples the run can record.

    Attributes:
        n: Number of complete samples recorded.
    """

    def __init__(self, sm: SimModel, data: mujoco.MjData, capacity: int) -> None:
        m = sm.model
        self._sm, self._data = sm, data
        self.n = 0
        self.t = np.zeros(capacity)
        self.qpos = np.zeros((capacity, m.nq))
        self.qvel = np.zeros((capacity, m.nv))
        self.act_force = np.zeros((capacity, m.nu))
        self.com = np.zeros((capacity, 3))
        self.com_vel = np.zeros((capacity, 3))
        self.angmom = np.zeros((capacity, 3))
        self.sites = np.zeros((capacity, m.nsite, 3))
        self.trunk_xmat = np.zeros((capacity, 9))
        self.base_xmat = np.zeros((capacity, 9))
        self.next_qpos = np.zeros((capacity, m.nq))
        self.next_qvel = np.zeros((capacity, m.nv))
        self.warnings = np.zeros((capacity, len(data.warning.number)), dtype=np.int32)
        self.contacts = ContactLog(sm, capacity)
        root = sm.root_body
        # views into `data` (MuJoCo's buffers never move during a run)
        self._qpos, self._qvel, self._act = data.qpos, data.qvel, data.actuator_force
        self._com, self._linvel = data.subtree_com[root], data.subtree_linvel[root]
        self._angmom, self._sites = data.subtree_angmom[root], data.site_xpos
        self._trunk, self._base = data.xmat[sm.trunk_body], data.xmat[root]
        self._warnings = data.warning.number

    def record_state(self, t: float) -> None:
        """Record the state half of sample `n` at motion time `t` (call after ``mj_step1``)."""
        i = self.n
        mujoco.mj_subtreeVel(self._sm.model, self._data)
        self.t[i] = t
        self.qpos[i] = self._qpos
        self.qvel[i] = self._qvel
        self.com[i] = self._com
        self.com_vel[i] = self._linvel
        self.angmom[i] = self._angmom
        self.sites[i] = self._sites
        self.trunk_xmat[i] = self._trunk
        self.base_xmat[i] = self._base

    def record_forces(self) -> None:
        """Record the force half of sample `n` and complete it (call after ``mj_step2``)."""
        i = self.n
        self.act_force[i] = self._act
        self.next_qpos[i] = self._qpos
        self.next_qvel[i] = self._qvel
        self.warnings[i] = self._warnings
        self.contacts.record(self._data, i)
        self.n = i + 1

    def batch(self, start: int, stop: int) -> SampleBatch:
        """The status rules' inputs of samples ``start .. stop - 1``, vectorised."""
        sl = slice(start, stop)
        normal, other = self.contacts.summary(start, stop)
        tilt = tilt_from_vertical_rad(self.trunk_xmat[sl, 8])
        return SampleBatch(
            start=start,
            t=self.t[sl],
            normal_force_n=normal,
            com_z=self.com[sl, 2],
            com_vz=self.com_vel[sl, 2],
            trunk_tilt_rad=np.asarray(tilt),
            other_contact=other,
            com_speed_mps=np.asarray(np.linalg.norm(self.com_vel[sl], axis=1)),
            base_pitch_rad=base_pitch(self.base_xmat[sl]),
        )

    def first_unstable(self, start: int, stop: int, max_speed: float) -> Instability | None:
        """The first of samples ``start .. stop - 1`` whose stepped state is unusable.

        Unusable: MuJoCo's reset warnings (``mjWARN_BADQACC``, ``mjWARN_BADCTRL``; MuJoCo
        resets the state itself, so NaN alone would go unnoticed), a non-finite state, or a
        speed beyond `max_speed` (`jumpgen.sim.stability.unstable_reason`).
        """
        if stop <= start:
            return None
        sl = slice(start, stop)
        last = self.warnings[stop - 1]  # the counters only grow
        calm = (
            last[BADQACC] == 0
            and last[BADCTRL] == 0
            and float(np.max(np.abs(self.next_qvel[sl]))) <= max_speed  # NaN is not calm
            and bool(np.isfinite(np.sum(self.next_qpos[sl], axis=1)).all())
        )
        if calm:
            return None
        speed = np.max(np.abs(self.next_qvel[sl]), axis=1)
        finite = np.isfinite(speed) & np.isfinite(np.sum(self.next_qpos[sl], axis=1))
        warned = (self.warnings[sl][:, [BADQACC, BADCTRL]] > 0).any(axis=1)
        bad = warned | ~finite | (speed > max_speed)
        if not bad.any():
            return None
        j = start + int(np.argmax(bad))
        w = self.warnings[j]
        reason = unstable_reason(
            int(w[BADQACC]),
            int(w[BADCTRL]),
            float(speed[j - start]),
            bool(finite[j - start]),
            max_speed,
        )
        return Instability(j, str(reason))

    def truncate(self, n: int) -> None:
        """Keep only the first `n` samples (the run stopped there)."""
        self.n = min(self.n, n)

    def sphere_positions(self) -> FloatArray:
        """Return the (n, n_points, 3) foot sphere centres of all samples [m]."""
        return self.sites[: self.n][:, self._sm.sphere_site_ids]

    def sphere_forces(self) -> FloatArray:
        """Return the (n, n_points, 3) world forces on the foot spheres of all samples [N]."""
        return self.contacts.sphere_forces(self.n)
