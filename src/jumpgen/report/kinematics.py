"""MuJoCo poses of saved motions: qpos rows from sim.csv, site positions by forward kinematics."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import mujoco
import numpy as np
import numpy.typing as npt

from jumpgen.errors import ResultsError
from jumpgen.results import BASE_COLUMNS

FloatArray = npt.NDArray[np.float64]


def hinge_joints(model: mujoco.MjModel) -> list[tuple[str, int]]:
    """Return (name, qpos address) of every non-free joint of the model."""
    return [
        (model.joint(j).name, int(model.jnt_qposadr[j]))
        for j in range(model.njnt)
        if model.jnt_type[j] != mujoco.mjtJoint.mjJNT_FREE
    ]


def qpos_rows(
    model: mujoco.MjModel, table: Mapping[str, np.ndarray], prefix: str = "q:"
) -> FloatArray:
    """Return the (n, nq) MuJoCo qpos of every row of a table.

    Args:
        model: The robot model (free joint first).
        table: Columns with ``base_x .. base_qz`` and ``<prefix><joint>`` (``q:`` in sim.csv,
            empty in trajectory.csv); joints absent from the table keep their ``qpos0``.
        prefix: Column-name prefix of the joint angles.

    Raises:
        ResultsError: A base column is missing.
    """
    lacking = [c for c in BASE_COLUMNS if c not in table]
    if lacking:
        raise ResultsError(f"table lacks base columns {lacking}")
    n = len(table[BASE_COLUMNS[0]])
    qpos = np.tile(model.qpos0, (n, 1))
    for k, name in enumerate(BASE_COLUMNS):
        qpos[:, k] = table[name]
    for name, adr in hinge_joints(model):
        column = f"{prefix}{name}"
        if column in table:
            qpos[:, adr] = table[column]
    return qpos


def site_positions(
    model: mujoco.MjModel, qpos: FloatArray, sites: Sequence[str], stride: int = 1
) -> FloatArray:
    """Return the (n, len(sites), 3) world positions of sites at every ``stride``-th row.

    Raises:
        ResultsError: A site is not in the model.
    """
    try:
        ids = [model.site(s).id for s in sites]
    except KeyError as exc:
        raise ResultsError(f"robot model has no site {exc}") from None
    data = mujoco.MjData(model)
    rows = qpos[::stride]
    out = np.zeros((len(rows), len(ids), 3))
    for i, row in enumerate(rows):
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        out[i] = data.site_xpos[ids]
    return out


def com_positions(model: mujoco.MjModel, qpos: FloatArray) -> FloatArray:
    """Return the (n, 3) world position of the whole robot's COM at every qpos row [m]."""
    free = np.flatnonzero(model.jnt_type == mujoco.mjtJoint.mjJNT_FREE)
    root = int(model.jnt_bodyid[free[0]]) if free.size else 0
    data = mujoco.MjData(model)
    out = np.zeros((len(qpos), 3))
    for i, row in enumerate(qpos):
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        out[i] = data.subtree_com[root]
    return out
