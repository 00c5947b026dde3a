"""Per-step task Jacobians from Pinocchio: toe (Eq. 5), centroidal momentum (Eq. 4), COM (Eq. 7).

Only Pinocchio's own algorithms are used (`computeCentroidalMap`, `jacobianCenterOfMass`,
`computeFrameJacobian`); the rows are then expressed in the sagittal reduced coordinates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.sagittal import SagittalMap


@dataclass(frozen=True)
class TaskRows:
    """Primary task rows at one configuration.

    Attributes:
        M: Rows (toe x, toe z, L_y, COM x, COM z) against the reduced rates ṡ, shape (5, 9).
        com_world: COM position (x, z) [m].
        toe_world: Toe site position (x, z) [m].
    """

    M: np.ndarray
    com_world: np.ndarray
    toe_world: np.ndarray


@dataclass
class TaskEvaluator:
    """Evaluates the primary task rows of the reduced state (owns a Pinocchio `Data`).

    Args:
        model: Pinocchio model (free-flyer root).
        smap: The sagittal reduced-coordinate map.
        toe_frame_id: Pinocchio frame id of the (left) toe site.
    """

    model: pin.Model
    smap: SagittalMap
    toe_frame_id: int
    data: pin.Data = field(init=False)
    _q_idx: np.ndarray = field(init=False)
    _q_role: np.ndarray = field(init=False)
    _T: np.ndarray = field(init=False)
    _M_full: np.ndarray = field(init=False)
    _toe_world: np.ndarray = field(init=False)
    _com_world: np.ndarray = field(init=False)
    M: np.ndarray = field(init=False)
    y: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self.data = self.model.createData()
        self._q_idx = np.array([i for idx in self.smap.role_q_idx for i in idx])
        self._q_role = np.array([3 + r for r, idx in enumerate(self.smap.role_q_idx) for _ in idx])
        self._T = self.smap.velocity_map(0.0)
        self._M_full = np.zeros((5, self.model.nv))
        self.M, self.y = np.zeros((5, 9)), np.zeros(5)
        # live views into `data` (its buffers are allocated once, in createData)
        self._toe_world = self.data.oMf[self.toe_frame_id].translation
        self._com_world = self.data.com[0]

    def q_full(self, s: np.ndarray) -> np.ndarray:
        """Full configuration of the reduced state (fast path of `SagittalMap.q_full`)."""
        q = self.smap.q_template.copy()
        q[0], q[2] = s[0], s[1]
        half = 0.5 * float(s[2])
        q[4], q[6] = math.sin(half), math.cos(half)
        q[self._q_idx] = s[self._q_role]
        return q

    def velocity_map(self, pitch: float) -> np.ndarray:
        """``T`` with ``v_full = T @ ṡ`` (updated in place; copy it to keep it)."""
        c, sn = math.cos(pitch), math.sin(pitch)
        T = self._T
        T[0, 0], T[2, 0], T[0, 1], T[2, 1] = c, sn, -sn, c
        return T

    def update(
        self, s: np.ndarray, M: np.ndarray | None = None, y: np.ndarray | None = None
    ) -> None:
        """Fill `M` (primary rows against ṡ, (5, 9)) and `y` at ``s``.

        ``y`` holds the positions matching the rows: toe x, toe z, 0 (L_y has none), COM x, z.

        The fast path of `evaluate`, writing into preallocated buffers (its own `M` and `y`
        unless others are given).
        """
        M = self.M if M is None else M
        y = self.y if y is None else y
        model, data, M_full = self.model, self.data, self._M_full
        q = self.q_full(s)
        Ag = pin.computeCentroidalMap(model, data, q)
        Jc = pin.jacobianCenterOfMass(model, data, q, False)
        Jt = pin.computeFrameJacobian(model, data, q, self.toe_frame_id, pin.LOCAL_WORLD_ALIGNED)
        M_full[0:2] = Jt[0:3:2]
        M_full[2] = Ag[4]
        M_full[3:5] = Jc[0:3:2]
        np.matmul(M_full, self.velocity_map(s[2]), out=M)
        y[0:2] = self._toe_world[0:3:2]
        y[3:5] = self._com_world[0:3:2]

    def evaluate(self, s: np.ndarray) -> TaskRows:
        """Compute the primary rows at the reduced state ``s`` (copies of the buffers)."""
        self.update(s)
        return TaskRows(self.M.copy(), self.y[3:5].copy(), self.y[0:2].copy())
