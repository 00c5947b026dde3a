"""Sagittal, symmetric reduced coordinates of a floating-base humanoid.

The reduced state ``s`` (named in `jumpgen.wholebody.layout`) holds the base position in the
world x-z plane [m], the base pitch about +y [rad] and the six pitch-role angles [rad], mapped
onto both sides by the robot spec. Every other coordinate of
the full Pinocchio configuration stays at its value in a template configuration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from jumpgen.vocabulary import ROLES
from jumpgen.wholebody.layout import BASE_PITCH, BASE_X, BASE_Z, N_STATE, SHOULDER

#: Index of the base pitch rate (angular y, base frame) in Pinocchio's free-flyer velocity.
V_BASE_PITCH_RATE = 4


@dataclass(frozen=True)
class SagittalMap:
    """Map between reduced sagittal coordinates and full Pinocchio ``q``/``v``.

    The per-step configuration map is `SagittalKinematics.update` (its `q`, fast path for one
    state); `q_full_many` / `v_full_many` map a whole trajectory at once.

    Attributes:
        q_template: Full configuration supplying every coordinate not in the reduced state.
        role_q_idx: For each role, the ``q`` indices of its joints (1 or 2, both sides).
        role_v_idx: For each role, the ``v`` indices of its joints.
        nv: Size of the full velocity.
    """

    q_template: np.ndarray
    role_q_idx: tuple[tuple[int, ...], ...]
    role_v_idx: tuple[tuple[int, ...], ...]
    nv: int

    def role_v_index(self, role: str) -> int:
        """Index in ``v`` of the (left) joint of pitch role ``role``."""
        return self.role_v_idx[ROLES.index(role)][0]

    def velocity_map(self, pitch: float) -> np.ndarray:
        """Matrix ``T`` (nv, 9) with ``v_full = T @ ṡ`` (Pinocchio base velocity is local)."""
        T = np.zeros((self.nv, N_STATE))
        c, sn = np.cos(pitch), np.sin(pitch)
        T[0, BASE_X], T[2, BASE_X] = c, sn  # local linear velocity = Rᵀ [ẋ, 0, ż]
        T[0, BASE_Z], T[2, BASE_Z] = -sn, c
        T[V_BASE_PITCH_RATE, BASE_PITCH] = 1.0
        for r, idx in enumerate(self.role_v_idx):
            T[list(idx), SHOULDER + r] = 1.0
        return T

    def q_full_many(self, states: np.ndarray) -> np.ndarray:
        """Full configurations (n, nq) of reduced states (n, 9), vectorised over samples."""
        n = len(states)
        q = np.tile(self.q_template, (n, 1))
        q[:, 0], q[:, 2] = states[:, BASE_X], states[:, BASE_Z]
        half = 0.5 * states[:, BASE_PITCH]
        q[:, 4], q[:, 6] = np.sin(half), np.cos(half)
        for r, idx in enumerate(self.role_q_idx):
            q[:, list(idx)] = states[:, [SHOULDER + r]]
        return q

    def v_full_many(self, states: np.ndarray, rates: np.ndarray) -> np.ndarray:
        """Full velocities (n, nv) of reduced rates (n, 9) at states (n, 9), vectorised."""
        v = np.zeros((len(states), self.nv))
        c, sn = np.cos(states[:, BASE_PITCH]), np.sin(states[:, BASE_PITCH])
        v[:, 0] = c * rates[:, BASE_X] - sn * rates[:, BASE_Z]
        v[:, 2] = sn * rates[:, BASE_X] + c * rates[:, BASE_Z]
        v[:, V_BASE_PITCH_RATE] = rates[:, BASE_PITCH]
        for r, idx in enumerate(self.role_v_idx):
            v[:, list(idx)] = rates[:, [SHOULDER + r]]
        return v

    def state_from_q(self, q: np.ndarray) -> np.ndarray:
        """Reduced state of a full configuration (the base pitch from its quaternion)."""
        pitch = 2.0 * np.arctan2(q[4], q[6])
        roles = [q[idx[0]] if idx else 0.0 for idx in self.role_q_idx]  # () : role lacking
        return np.array([q[0], q[2], pitch, *roles])


def build_sagittal_map(
    model: pin.Model, role_joints: dict[str, tuple[str, ...]], q_template: np.ndarray
) -> SagittalMap:
    """Build the map from the role → joint names of a robot spec.

    Args:
        model: Pinocchio model with a free-flyer root.
        role_joints: For each role of `ROLES`, its joint names (one or both sides).
        q_template: Full configuration for every coordinate outside the reduced state.
    """
    q_idx, v_idx = [], []
    for role in ROLES:
        jids = [model.getJointId(name) for name in role_joints[role]]
        q_idx.append(tuple(model.joints[j].idx_q for j in jids))
        v_idx.append(tuple(model.joints[j].idx_v for j in jids))
    return SagittalMap(np.array(q_template, dtype=float), tuple(q_idx), tuple(v_idx), model.nv)
