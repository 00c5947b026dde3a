"""The measured columns of `sim.csv`, built vectorised from the raw recording.

Column names and order are those of `jumpgen.results.schema.SIM_CSV`.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from jumpgen.results.schema import (
    BASE_COLUMNS,
    joint_columns,
    point_force_column,
    site_force_columns,
    site_position_columns,
)
from jumpgen.sim.recorder import Recorder
from jumpgen.sim.setup import SimModel

FloatArray = npt.NDArray[np.float64]


def zmp_x(
    site_pos: FloatArray, force: FloatArray, radius_m: float, threshold_n: float
) -> FloatArray:
    """Return the measured ZMP x on the floor from the sphere forces, NaN without contact [m].

    Each sphere's force acts at the sphere's lowest point (directly below its centre on a
    plane); the ZMP is where the moment about y of all of them vanishes:
    ``x = (Σ x_i f_zi − Σ z_i f_xi) / Σ f_zi``.

    Args:
        site_pos: (n, n_points, 3) sphere centres [m].
        force: (n, n_points, 3) world forces on the spheres [N].
        radius_m: Sphere radius [m].
        threshold_n: Below this total normal force the ZMP is undefined [N].
    """
    fz = force[:, :, 2]
    total = fz.sum(axis=1)
    moment = (site_pos[:, :, 0] * fz - (site_pos[:, :, 2] - radius_m) * force[:, :, 0]).sum(1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = moment / total
    out[total <= threshold_n] = np.nan
    return np.asarray(out)


def _pitch_of_axes(xmat: FloatArray) -> FloatArray:
    """Pitch about +y of bodies from their (n, 9) rotation matrices [rad]."""
    return np.asarray(np.arctan2(xmat[:, 2], xmat[:, 8]))


def build_table(sm: SimModel, rec: Recorder, threshold_n: float) -> dict[str, FloatArray]:
    """Return the `sim.csv` columns of the recorded samples, in `SIM_CSV` order.

    See docs/simulation.md for what each column measures.

    Args:
        sm: The simulation model (names, indices).
        rec: The finished recording.
        threshold_n: Contact force threshold for the ZMP [N].
    """
    n = rec.n
    qpos, qvel, tau = rec.qpos[:n], rec.qvel[:n], rec.act_force[:n]
    site, force = rec.sphere_positions(), rec.sphere_forces()
    cols: dict[str, FloatArray] = {"t": rec.t[:n].copy()}
    cols["com_x"], cols["com_z"] = rec.com[:n, 0].copy(), rec.com[:n, 2].copy()
    cols["com_vx"], cols["com_vz"] = rec.com_vel[:n, 0].copy(), rec.com_vel[:n, 2].copy()
    for k, name in enumerate(BASE_COLUMNS):
        cols[name] = qpos[:, k].copy()
    cols["L_y"] = rec.angmom[:n, 1].copy()
    for a, joint in enumerate(sm.joint_names):
        q_col, v_col, tau_col = joint_columns(joint)
        cols[q_col] = qpos[:, sm.act_qpos[a]].copy()
        cols[v_col] = qvel[:, sm.act_dof[a]].copy()
        cols[tau_col] = tau[:, a].copy()
    for point in sm.foot.names:
        cols[point_force_column(point)] = force[:, sm.foot.mask((point,)), 2].sum(axis=1)
    for k, name in enumerate(sm.sphere_sites):
        fx_col, fz_col = site_force_columns(name)
        cols[fx_col], cols[fz_col] = force[:, k, 0].copy(), force[:, k, 2].copy()
    cols["zmp_x"] = zmp_x(site, force, sm.radius_m, threshold_n)
    # the left foot's line of the foot rule: its tiptoe pivot and its raised points' mean
    left, stays = sm.foot.side_mask("left"), sm.foot.stays_on_tiptoe
    pivot = site[:, left & stays].mean(axis=1)
    raised = site[:, left & ~stays].mean(axis=1)
    cols["heel_z"], cols["toe_z"] = raised[:, 2].copy(), pivot[:, 2].copy()
    cols["foot_pitch"] = np.arctan2(raised[:, 2] - pivot[:, 2], pivot[:, 0] - raised[:, 0])
    for k, name in enumerate(sm.sphere_sites):
        x_col, z_col = site_position_columns(name)
        cols[x_col], cols[z_col] = site[:, k, 0].copy(), site[:, k, 2].copy()
    cols["trunk_pitch"] = _pitch_of_axes(rec.trunk_xmat[:n])
    cols["base_pitch"] = _pitch_of_axes(rec.base_xmat[:n])
    w_world = np.einsum("nij,nj->ni", rec.base_xmat[:n].reshape(n, 3, 3), qvel[:, 3:6])
    cols["base_pitch_rate"] = w_world[:, 1].copy()
    return cols
