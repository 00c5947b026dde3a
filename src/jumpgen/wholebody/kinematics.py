"""Pinocchio quantities at one reduced state, computed once per step and shared by the tasks.

Only Pinocchio's own algorithms are used (`computeCentroidalMap`, `jacobianCenterOfMass`,
`computeFrameJacobian`); each task takes its rows from them and expresses them against the
reduced rates ṡ with the velocity map ``T`` (``v_full = T @ ṡ``). This plays the part of
pink's ``Configuration``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.layout import BASE_PITCH, BASE_X, BASE_Z, N_STATE, SHOULDER
from jumpgen.wholebody.sagittal import SagittalMap


@dataclass
class SagittalKinematics:
    """Kinematics of the reduced state of the current step (owns a Pinocchio `Data`).

    `update` refreshes every array in place (no allocation per step); the arrays are live
    views, valid until the next `update`.

    Args:
        model: Pinocchio model (free-flyer root).
        smap: The sagittal reduced-coordinate map.
        toe_frame_id: Pinocchio frame id of the (left) toe site.

    Attributes:
        state: The reduced state of the last `update`, (9,).
        state_list: The same as plain floats (cheaper for scalar rules).
        state_rate_before: ṡ of the previous step (zeros before the first), (9,); set by
            the caller after each step.
        centroidal_map: Pinocchio's centroidal momentum matrix ``A_G``, (6, nv).
        com_jacobian: COM Jacobian against the full velocity, (3, nv).
        toe_jacobian: Toe-site Jacobian, LOCAL_WORLD_ALIGNED, (6, nv).
        com_world: COM position (x, y, z), world [m], (3,).
        toe_world: Toe-site position (x, y, z), world [m], (3,).
        velocity_map: ``T`` (nv, 9) at the current base pitch.
    """

    model: pin.Model
    smap: SagittalMap
    toe_frame_id: int
    data: pin.Data = field(init=False)
    state: np.ndarray = field(init=False)
    state_list: list[float] = field(init=False)
    state_rate_before: np.ndarray = field(init=False)
    centroidal_map: np.ndarray = field(init=False)
    com_jacobian: np.ndarray = field(init=False)
    toe_jacobian: np.ndarray = field(init=False)
    com_world: np.ndarray = field(init=False)
    toe_world: np.ndarray = field(init=False)
    velocity_map: np.ndarray = field(init=False)
    _q_idx: np.ndarray = field(init=False)
    _q_role: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self._q_idx = np.array([i for idx in self.smap.role_q_idx for i in idx])
        self._q_role = np.array(
            [SHOULDER + r for r, idx in enumerate(self.smap.role_q_idx) for _ in idx]
        )
        self.velocity_map = self.smap.velocity_map(0.0)
        self.state, self.state_rate_before = np.zeros(N_STATE), np.zeros(N_STATE)
        self.state_list = self.state.tolist()
        nv = self.model.nv
        self.centroidal_map, self.com_jacobian = np.zeros((6, nv)), np.zeros((3, nv))
        self.toe_jacobian = np.zeros((6, nv))
        # live views into `data` (its buffers are allocated once, in createData)
        self.toe_world = self.data.oMf[self.toe_frame_id].translation
        self.com_world = self.data.com[0]

    def q_full(self, s: np.ndarray) -> np.ndarray:
        """Full configuration of the reduced state (fast path of `SagittalMap.q_full_many`)."""
        return self._q_full(s, s.tolist())

    def _q_full(self, s: np.ndarray, sl: list[float]) -> np.ndarray:
        """`q_full` of ``s``, given ``sl = s.tolist()``."""
        q = self.smap.q_template.copy()
        q[0], q[2] = sl[BASE_X], sl[BASE_Z]
        half = 0.5 * sl[BASE_PITCH]
        q[4], q[6] = math.sin(half), math.cos(half)
        q[self._q_idx] = s[self._q_role]
        return q

    def update_velocity_map(self, pitch: float) -> np.ndarray:
        """``T`` with ``v_full = T @ ṡ`` at base pitch ``pitch`` (in place; copy to keep it)."""
        c, sn = math.cos(pitch), math.sin(pitch)
        T = self.velocity_map
        T[0, BASE_X], T[2, BASE_X], T[0, BASE_Z], T[2, BASE_Z] = c, sn, -sn, c
        return T

    def update(self, s: np.ndarray) -> None:
        """Evaluate the Pinocchio quantities at the reduced state ``s``."""
        model, data = self.model, self.data
        self.state = s
        self.state_list = sl = s.tolist()
        q = self._q_full(s, sl)
        self.centroidal_map = pin.computeCentroidalMap(model, data, q)
        self.com_jacobian = pin.jacobianCenterOfMass(model, data, q, False)
        self.toe_jacobian = pin.computeFrameJacobian(
            model, data, q, self.toe_frame_id, pin.LOCAL_WORLD_ALIGNED
        )
        self.update_velocity_map(sl[BASE_PITCH])
