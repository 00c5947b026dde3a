"""Conversions between Pinocchio free-flyer q/v and MuJoCo free-joint qpos/qvel.

Pinocchio: ``q = [x y z qx qy qz qw, joints]``, ``v = [v_lin, w, joint rates]`` with the base
linear and angular velocity both in the base (local) frame.
MuJoCo: ``qpos = [x y z qw qx qy qz, joints]``, ``qvel = [v_lin, w, joint rates]`` with the
linear velocity in the world frame and the angular velocity in the base (local) frame.
The joint parts are identical when both models come from the same MJCF (tested).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]


def quat_xyzw_to_matrix(quat_xyzw: npt.ArrayLike) -> FloatArray:
    """Return the rotation matrix of a quaternion given as (x, y, z, w), normalized first."""
    x, y, z, w = np.asarray(quat_xyzw, dtype=float) / np.linalg.norm(quat_xyzw)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def pin_to_mj_qpos(q: npt.ArrayLike) -> FloatArray:
    """Return MuJoCo qpos from Pinocchio q (quaternion x,y,z,w -> w,x,y,z)."""
    q = np.asarray(q, dtype=float)
    out = q.copy()
    out[3] = q[6]
    out[4:7] = q[3:6]
    return out


def mj_to_pin_q(qpos: npt.ArrayLike) -> FloatArray:
    """Return Pinocchio q from MuJoCo qpos (quaternion w,x,y,z -> x,y,z,w)."""
    qpos = np.asarray(qpos, dtype=float)
    out = qpos.copy()
    out[3:6] = qpos[4:7]
    out[6] = qpos[3]
    return out


def pin_to_mj_qvel(q: npt.ArrayLike, v: npt.ArrayLike) -> FloatArray:
    """Return MuJoCo qvel from Pinocchio (q, v): base linear velocity local -> world."""
    q = np.asarray(q, dtype=float)
    out = np.array(v, dtype=float, copy=True)
    out[0:3] = quat_xyzw_to_matrix(q[3:7]) @ out[0:3]
    return out


def mj_to_pin_v(qpos: npt.ArrayLike, qvel: npt.ArrayLike) -> FloatArray:
    """Return Pinocchio v from MuJoCo (qpos, qvel): base linear velocity world -> local."""
    qpos = np.asarray(qpos, dtype=float)
    out = np.array(qvel, dtype=float, copy=True)
    out[0:3] = quat_xyzw_to_matrix(qpos[[4, 5, 6, 3]]).T @ out[0:3]
    return out
