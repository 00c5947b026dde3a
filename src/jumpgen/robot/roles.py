"""The symmetric role map: six sagittal pitch-role values -> the full joint vector.

The paper plans the sagittal motion with one angle per role (``ROLES``), applied to both sides.
`apply_roles` is the one function that maps a 6-vector of role values into a joint vector;
`role_matrix` is its linear (velocity) form, ``v_joints = S @ v_roles``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import numpy.typing as npt

from jumpgen.robot.spec import ROLES, SidePair

__all__ = ["ROLES", "apply_roles", "role_joint_indices", "role_matrix"]

FloatArray = npt.NDArray[np.float64]


def role_joint_indices(
    roles: Mapping[str, SidePair], joint_names: Sequence[str]
) -> tuple[tuple[int, ...], ...]:
    """Return, per role in `ROLES` order, the distinct joint indices it drives.

    Args:
        roles: Role -> (left, right) joint names, as in `RobotSpec.roles`.
        joint_names: The actuated joint names in model order.

    Returns:
        One tuple per role: two indices, one when left and right are the same joint, none
        for a role the robot lacks.
    """
    index = {n: i for i, n in enumerate(joint_names)}
    out: list[tuple[int, ...]] = []
    for role in ROLES:
        pair = roles.get(role)  # None: an optional role the robot lacks (no joints)
        out.append(
            () if pair is None else tuple(dict.fromkeys((index[pair.left], index[pair.right])))
        )
    return tuple(out)


def role_matrix(indices: Sequence[Sequence[int]], n_joints: int) -> FloatArray:
    """Return the selection matrix S (n_joints x 6) with ``v_joints = S @ v_roles``.

    Args:
        indices: Output of `role_joint_indices`.
        n_joints: Number of actuated joints.
    """
    S = np.zeros((n_joints, len(ROLES)))
    for col, idx in enumerate(indices):
        S[list(idx), col] = 1.0
    return S


def apply_roles(
    base: npt.ArrayLike, role_values: npt.ArrayLike, indices: Sequence[Sequence[int]]
) -> FloatArray:
    """Return a copy of the joint vector `base` with the role joints set to `role_values`.

    Args:
        base: Joint vector (n_joints,) supplying every non-role joint.
        role_values: The 6 role values in `ROLES` order (angles, rates or accelerations).
        indices: Output of `role_joint_indices`.

    Returns:
        The full joint vector; both sides of a role get the same value.
    """
    out = np.array(base, dtype=float, copy=True)
    values = np.asarray(role_values, dtype=float)
    if values.shape != (len(ROLES),):
        raise ValueError(f"role_values must have shape ({len(ROLES)},), got {values.shape}")
    for value, idx in zip(values, indices, strict=True):
        out[list(idx)] = value
    return out
