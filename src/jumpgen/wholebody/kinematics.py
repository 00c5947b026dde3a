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

#: Row of ``L_y`` (angular y, about the COM) in Pinocchio's centroidal momentum matrix.
_ANGULAR_Y = slice(4, 5)
#: Rows x and z of a 3-vector or of a 3-row Jacobian.
_XZ = slice(0, 3, 2)
#: Flat indices in ``T`` (nv × 9, row-major) of the base rotation: row (local x or z of the
#: base velocity) × column (world ẋ_0 or ż_0).
_T_X_X, _T_Z_X = 0 * N_STATE + BASE_X, 2 * N_STATE + BASE_X
_T_X_Z, _T_Z_Z = 0 * N_STATE + BASE_Z, 2 * N_STATE + BASE_Z


@dataclass
class SagittalKinematics:
    """Kinematics of the reduced state of the current step (owns a Pinocchio `Data`).

    `update` refreshes every array in place (`q`, `velocity_map`, the Pinocchio quantities):
    the Pinocchio quantities are live views into its `Data` (bound once, never re-created),
    valid until the next `update`; only `toe_jacobian` is a new array at each `update`
    (Pinocchio returns it so).

    Args:
        model: Pinocchio model (free-flyer root).
        smap: The sagittal reduced-coordinate map.
        toe_frame_id: Pinocchio frame id of the (left) toe site.

    Attributes:
        state: The reduced state of the last `update`, (9,).
        state_list: The same as plain floats (cheaper for scalar rules).
        state_rate_before: ṡ of the previous step (zeros before the first), (9,); set by
            the caller after each step.
        centroidal_map: Pinocchio's centroidal momentum matrix ``A_G`` (``data.Ag``), (6, nv).
        angular_momentum_y_row: Its row of ``L_y`` (angular y, about the COM), (1, nv).
        com_jacobian: COM Jacobian against the full velocity (``data.Jcom``), (3, nv).
        com_jacobian_xz: Its rows x and z, (2, nv).
        toe_jacobian: Toe-site Jacobian, LOCAL_WORLD_ALIGNED, (6, nv).
        com_world: COM position (x, y, z), world [m], (3,).
        toe_world: Toe-site position (x, y, z), world [m], (3,).
        velocity_map: ``T`` (nv, 9) at the current base pitch.
        q: Pinocchio's full configuration of the reduced state (a buffer rewritten by every
            `update`; copy to keep it), (nq,).
    """

    model: pin.Model
    smap: SagittalMap
    toe_frame_id: int
    data: pin.Data = field(init=False)
    state: np.ndarray = field(init=False)
    state_list: list[float] = field(init=False)
    state_rate_before: np.ndarray = field(init=False)
    centroidal_map: np.ndarray = field(init=False)
    angular_momentum_y_row: np.ndarray = field(init=False)
    com_jacobian: np.ndarray = field(init=False)
    com_jacobian_xz: np.ndarray = field(init=False)
    toe_jacobian: np.ndarray = field(init=False)
    com_world: np.ndarray = field(init=False)
    toe_world: np.ndarray = field(init=False)
    velocity_map: np.ndarray = field(init=False)
    _q_idx: np.ndarray = field(init=False)
    _q_role: np.ndarray = field(init=False)
    q: np.ndarray = field(init=False)
    _velocity_map_flat: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self._q_idx = np.array([i for idx in self.smap.role_q_idx for i in idx])
        self._q_role = np.array(
            [SHOULDER + r for r, idx in enumerate(self.smap.role_q_idx) for _ in idx]
        )
        self.velocity_map = self.smap.velocity_map(0.0)
        self._velocity_map_flat = self.velocity_map.reshape(-1)  # a view: T is contiguous
        self.state, self.state_rate_before = np.zeros(N_STATE), np.zeros(N_STATE)
        self.state_list = self.state.tolist()
        self.q = self.smap.q_template.copy()  # the configuration of `update`, in place
        self.toe_jacobian = np.zeros((6, self.model.nv))
        # live views into `data` (its buffers are allocated once, in createData; Pinocchio's
        # algorithms write into them, their return values are copies)
        self.centroidal_map, self.com_jacobian = self.data.Ag, self.data.Jcom
        self.angular_momentum_y_row = self.centroidal_map[_ANGULAR_Y]
        self.com_jacobian_xz = self.com_jacobian[_XZ]
        self.toe_world = self.data.oMf[self.toe_frame_id].translation
        self.com_world = self.data.com[0]

    def update(self, s: np.ndarray) -> None:
        """Evaluate the Pinocchio quantities at the reduced state ``s``."""
        model, data, q = self.model, self.data, self.q
        self.state = s
        self.state_list = sl = s.tolist()
        # the full configuration into its buffer (only the reduced coordinates change; the
        # per-step form of `SagittalMap.q_full_many`)
        q[0], q[2] = sl[BASE_X], sl[BASE_Z]
        pitch = sl[BASE_PITCH]
        half = 0.5 * pitch
        q[4], q[6] = math.sin(half), math.cos(half)
        q[self._q_idx] = s[self._q_role]
        pin.computeCentroidalMap(model, data, q)  # into data.Ag (`centroidal_map`)
        pin.jacobianCenterOfMass(model, data, q, False)  # into data.Jcom (`com_jacobian`)
        self.toe_jacobian = pin.computeFrameJacobian(
            model, data, q, self.toe_frame_id, pin.LOCAL_WORLD_ALIGNED
        )
        # T at the base pitch (the per-step form of `SagittalMap.velocity_map`)
        c, sn = math.cos(pitch), math.sin(pitch)
        flat = self._velocity_map_flat
        flat[_T_X_X], flat[_T_Z_X], flat[_T_X_Z], flat[_T_Z_Z] = c, sn, -sn, c
