"""Sagittal, symmetric reduced coordinates of a floating-base humanoid.

The reduced state is ``s = [x_0, z_0, pitch_0, θ_shoulder, θ_elbow, θ_trunk, θ_hip, θ_knee,
θ_ankle]``: base position in the world x-z plane [m], base pitch about +y [rad] and the six
pitch-role angles [rad], mapped onto both sides by the robot spec. Every other coordinate of
the full Pinocchio configuration stays at its value in a template configuration.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

#: Index of each pitch role in the 6-vector of role angles.
ROLE_INDEX = {"shoulder": 0, "elbow": 1, "trunk": 2, "hip": 3, "knee": 4, "ankle": 5}
#: Size of the reduced state: 3 base coordinates + 6 roles.
N_STATE = 9


@dataclass(frozen=True)
class SagittalMap:
    """Map between reduced sagittal coordinates and full Pinocchio ``q``/``v``.

    The per-step configuration map is `TaskEvaluator.q_full` (fast path for one state);
    `q_full_many` / `v_full_many` map a whole trajectory at once.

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

    def velocity_map(self, pitch: float) -> np.ndarray:
        """Matrix ``T`` (nv, 9) with ``v_full = T @ ṡ`` (Pinocchio base velocity is local)."""
        T = np.zeros((self.nv, N_STATE))
        c, sn = np.cos(pitch), np.sin(pitch)
        T[0, 0], T[2, 0] = c, sn  # local linear velocity = Rᵀ [ẋ, 0, ż]
        T[0, 1], T[2, 1] = -sn, c
        T[4, 2] = 1.0
        for r, idx in enumerate(self.role_v_idx):
            T[list(idx), 3 + r] = 1.0
        return T

    def q_full_many(self, states: np.ndarray) -> np.ndarray:
        """Full configurations (n, nq) of reduced states (n, 9), vectorised over samples."""
        n = len(states)
        q = np.tile(self.q_template, (n, 1))
        q[:, 0], q[:, 2] = states[:, 0], states[:, 1]
        half = 0.5 * states[:, 2]
        q[:, 4], q[:, 6] = np.sin(half), np.cos(half)
        for r, idx in enumerate(self.role_q_idx):
            q[:, list(idx)] = states[:, [3 + r]]
        return q

    def v_full_many(self, states: np.ndarray, rates: np.ndarray) -> np.ndarray:
        """Full velocities (n, nv) of reduced rates (n, 9) at states (n, 9), vectorised."""
        v = np.zeros((len(states), self.nv))
        c, sn = np.cos(states[:, 2]), np.sin(states[:, 2])
        v[:, 0] = c * rates[:, 0] - sn * rates[:, 1]
        v[:, 2] = sn * rates[:, 0] + c * rates[:, 1]
        v[:, 4] = rates[:, 2]
        for r, idx in enumerate(self.role_v_idx):
            v[:, list(idx)] = rates[:, [3 + r]]
        return v

    def state_from_q(self, q: np.ndarray) -> np.ndarray:
        """Reduced state of a full configuration (the base pitch from its quaternion)."""
        pitch = 2.0 * np.arctan2(q[4], q[6])
        roles = [q[idx[0]] for idx in self.role_q_idx]
        return np.array([q[0], q[2], pitch, *roles])


def build_sagittal_map(
    model: pin.Model, role_joints: dict[str, tuple[str, ...]], q_template: np.ndarray
) -> SagittalMap:
    """Build the map from the role → joint names of a robot spec.

    Args:
        model: Pinocchio model with a free-flyer root.
        role_joints: For each role of `ROLE_INDEX`, its joint names (one or both sides).
        q_template: Full configuration for every coordinate outside the reduced state.
    """
    q_idx, v_idx = [], []
    for role in ROLE_INDEX:
        jids = [model.getJointId(name) for name in role_joints[role]]
        q_idx.append(tuple(model.joints[j].idx_q for j in jids))
        v_idx.append(tuple(model.joints[j].idx_v for j in jids))
    return SagittalMap(np.array(q_template, dtype=float), tuple(q_idx), tuple(v_idx), model.nv)
