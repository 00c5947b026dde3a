"""How faithfully the simulation executed the plan: the measured motion against the planned one.

Every figure compares a simulated table (`SimResult.table`, motion time) with the joint
trajectory it executed, over the ground phase (motion start to the planned take-off).
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from jumpgen.sim.metrics import point_load
from jumpgen.vocabulary import GRAVITY_M_S2

FloatArray = npt.NDArray[np.float64]
NAN = float("nan")


@dataclass(frozen=True)
class Tracking:
    """Simulated against planned, over the ground phase.

    Attributes:
        com_error_max_m: Largest distance between the simulated and the planned COM (x-z) [m].
        joint_rms_error_rad: RMS of every joint's angle error over every sample [rad].
        takeoff_time_error_s: Simulated minus planned take-off time [s] (NaN: no take-off).
        takeoff_velocity_error: Simulated minus planned vertical take-off velocity, relative to
            the planned one [-] (NaN: no take-off).
        takeoff_velocity_error_same_time: Simulated vertical take-off velocity minus the
            plan's vertical COM velocity at the same instant (the simulated take-off; after
            the planned take-off the plan's ballistic flight), relative to the planned
            take-off velocity [-] (NaN: no take-off). Near the end of the push the plan is
            almost ballistic (its force falls to zero), so a take-off that comes ``δt`` early
            or late differs by about ``g δt`` from the planned velocity although it follows
            the plan; this figure leaves that out and keeps the velocity the motion has.
        heel_off_s: First time the heels carry no load, simulated [s] (NaN: never).
        heel_off_planned_s: The same in the plan [s] (NaN: never).
        airborne_before_takeoff_s: Total time without foot load before the take-off [s].
        airborne_longest_s: The longest such interval [s].
        torque_ratio_max: Largest |simulated joint torque| / its limit [-].
        torque_ratio_joint: The joint where it occurs.
        saturation_share: Share of the simulated ground-phase samples (motion start to the
            simulated take-off, or to the planned one without a take-off) on which at least
            one servo delivers its whole force range [-].
        saturation_joint: The joint saturated on the most of those samples ("" when none).
    """

    com_error_max_m: float
    joint_rms_error_rad: float
    takeoff_time_error_s: float
    takeoff_velocity_error: float
    takeoff_velocity_error_same_time: float
    heel_off_s: float
    heel_off_planned_s: float
    airborne_before_takeoff_s: float
    airborne_longest_s: float
    torque_ratio_max: float
    torque_ratio_joint: str
    saturation_share: float
    saturation_joint: str

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the ``tracking`` entry of a summary.json scenario)."""
        return asdict(self)


@dataclass(frozen=True)
class PlannedMotion:
    """What the plan says, on its own time grid.

    Attributes:
        t: Motion time [s], (n,).
        joints_rad: (n, n_joints) planned joint angles, `joint_names` order [rad].
        joint_names: The joints.
        com_world: (n, 2) planned COM x, z [m].
        takeoff_time_s: Planned take-off [s].
        takeoff_vz_mps: Planned vertical COM velocity at take-off [m/s].
        heel_off_s: Planned first instant without heel load [s] (NaN: never).
        point_names: The contact point names of the foot model (``grf_<point>_z`` columns).
        raised_points: The names the tiptoe raises (the heels: their load ends at heel-off).
    """

    t: FloatArray
    joints_rad: FloatArray
    joint_names: tuple[str, ...]
    com_world: FloatArray
    takeoff_time_s: float
    takeoff_vz_mps: float
    heel_off_s: float
    point_names: tuple[str, ...]
    raised_points: tuple[str, ...]


def _first(t: FloatArray, mask: npt.NDArray[np.bool_]) -> float:
    idx = np.flatnonzero(mask)
    return float(t[idx[0]]) if idx.size else NAN


def _longest_run(mask: npt.NDArray[np.bool_]) -> int:
    """Length of the longest run of True in `mask`."""
    padded = np.concatenate(([0], mask.astype(np.int8), [0]))
    edges = np.flatnonzero(np.diff(padded))
    return int(np.max(edges[1::2] - edges[::2])) if edges.size else 0


#: A servo counts as saturated within this share of its force range.
SATURATION_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Saturation:
    """How often the servos run at their force range over the ground phase.

    Attributes:
        share: Share of the samples with at least one servo saturated [-].
        joint: The joint saturated on the most samples ("" when none).
    """

    share: float
    joint: str


def saturation(
    table: dict[str, FloatArray], torque_limits_nm: dict[str, float], rows: slice
) -> Saturation:
    """The servo saturation over ``rows`` of the simulated table (`Tracking.saturation_share`)."""
    counts: dict[str, npt.NDArray[np.bool_]] = {
        name: np.abs(table[f"tau:{name}"][rows]) >= limit * (1.0 - SATURATION_TOLERANCE)
        for name, limit in torque_limits_nm.items()
        if f"tau:{name}" in table
    }
    if not counts:
        return Saturation(NAN, "")
    any_saturated = np.any(np.stack(list(counts.values())), axis=0)
    if any_saturated.size == 0:
        return Saturation(NAN, "")
    worst = max(counts, key=lambda n: int(np.count_nonzero(counts[n])))
    joint = worst if counts[worst].any() else ""
    return Saturation(float(np.mean(any_saturated)), joint)


def planned_vz_at(plan: PlannedMotion, t_s: float) -> float:
    """The plan's vertical COM velocity at motion time ``t_s`` [m/s].

    Up to the planned take-off, the central difference of the planned COM height (linearly
    interpolated between samples); after it, the planned take-off velocity less ``g`` times
    the time since (the plan's ballistic flight).
    """
    if t_s >= plan.takeoff_time_s:
        return plan.takeoff_vz_mps - GRAVITY_M_S2 * (t_s - plan.takeoff_time_s)
    ok = np.isfinite(plan.com_world[:, 1]) & (plan.t <= plan.takeoff_time_s)
    if np.count_nonzero(ok) < 2:
        return NAN
    vz = np.gradient(plan.com_world[ok, 1], plan.t[ok])
    return float(np.interp(t_s, plan.t[ok], vz))


def tracking(
    table: dict[str, FloatArray],
    plan: PlannedMotion,
    takeoff_index: int | None,
    torque_limits_nm: dict[str, float],
    threshold_n: float,
    jump_start_s: float = 0.0,
) -> Tracking:
    """Compare a simulated table with the plan it executed.

    Args:
        table: The simulated columns (`SimResult.table`).
        plan: The planned motion.
        takeoff_index: Row of the simulated take-off, None when there was none.
        torque_limits_nm: Joint -> torque limit [N·m].
        threshold_n: A sphere carries load above this normal force [N].
        jump_start_s: Heel-off is looked for from this motion time on [s] (after the preparation).

    Returns:
        The tracking figures.
    """
    t = table["t"]
    if t.size == 0:
        return Tracking(
            com_error_max_m=NAN,
            joint_rms_error_rad=NAN,
            takeoff_time_error_s=NAN,
            takeoff_velocity_error=NAN,
            takeoff_velocity_error_same_time=NAN,
            heel_off_s=NAN,
            heel_off_planned_s=plan.heel_off_s,
            airborne_before_takeoff_s=NAN,
            airborne_longest_s=NAN,
            torque_ratio_max=NAN,
            torque_ratio_joint="",
            saturation_share=NAN,
            saturation_joint="",
        )
    t_end = plan.takeoff_time_s
    ground = t < t_end
    com_plan = np.column_stack([np.interp(t, plan.t, plan.com_world[:, i]) for i in range(2)])
    com_sim = np.column_stack((table["com_x"], table["com_z"]))
    com_err = np.linalg.norm(com_sim - com_plan, axis=1)
    errors = [
        table[f"q:{name}"] - np.interp(t, plan.t, plan.joints_rad[:, k])
        for k, name in enumerate(plan.joint_names)
        if f"q:{name}" in table
    ]
    sq = np.concatenate([e[ground] ** 2 for e in errors]) if errors else np.array([NAN])
    load = point_load(table, plan.point_names)
    end = takeoff_index if takeoff_index is not None else t.size
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    free = load[:end] <= threshold_n
    airborne = float(np.count_nonzero(free)) * dt
    raised_load = point_load(table, plan.raised_points)
    heel_off = _first(t, (t >= jump_start_s) & (raised_load <= threshold_n))
    ratios = {
        name: float(np.max(np.abs(table[f"tau:{name}"])) / limit)
        for name, limit in torque_limits_nm.items()
        if f"tau:{name}" in table
    }
    worst = max(ratios, key=ratios.__getitem__) if ratios else ""
    ground_end = takeoff_index if takeoff_index is not None else int(np.count_nonzero(ground))
    sat = saturation(table, torque_limits_nm, slice(0, ground_end))
    if takeoff_index is not None:
        t_err = float(t[takeoff_index]) - plan.takeoff_time_s
        vz = float(table["com_vz"][takeoff_index])
        v_to = plan.takeoff_vz_mps
        v_err = (vz - v_to) / v_to if v_to else NAN
        v_same = planned_vz_at(plan, float(t[takeoff_index]))
        v_err_same = (vz - v_same) / v_to if v_to else NAN
    else:
        t_err = v_err = v_err_same = NAN
    return Tracking(
        com_error_max_m=float(np.max(com_err[ground])) if ground.any() else NAN,
        joint_rms_error_rad=float(math.sqrt(float(np.mean(sq)))),
        takeoff_time_error_s=t_err,
        takeoff_velocity_error=v_err,
        takeoff_velocity_error_same_time=v_err_same,
        heel_off_s=heel_off,
        heel_off_planned_s=plan.heel_off_s,
        airborne_before_takeoff_s=airborne,
        airborne_longest_s=_longest_run(free) * dt,
        torque_ratio_max=ratios.get(worst, NAN),
        torque_ratio_joint=worst,
        saturation_share=sat.share,
        saturation_joint=sat.joint,
    )
