"""Jump measurements, all taken from the simulated table (never from the plan)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from jumpgen.results.schema import point_force_column
from jumpgen.robot import ROLES
from jumpgen.sim.status import SimStatus

FloatArray = npt.NDArray[np.float64]
NAN = float("nan")


@dataclass(frozen=True)
class JumpMetrics:
    """What the simulation measured (NaN where undefined, e.g. no flight).

    Attributes:
        status: Outcome (`SimStatus` value).
        standing_com_z_m: COM height of the initial posture after settling (motion t = 0) [m].
        jump_height_m: Apex COM z minus `standing_com_z_m` (the paper's measure) [m].
        apex_rise_m: Apex COM z minus the COM z at take-off [m].
        foot_clearance_m: Lowest contact-sphere bottom point above the floor at the apex [m].
        takeoff_time_s: First sample of the flight (no load on any foot sphere) [s].
        apex_time_s: Sample of the highest COM in flight [s].
        flight_time_s: Ballistic flight time, 2 × (apex − take-off) [s].
        takeoff_velocity_mps: COM vertical velocity at take-off [m/s].
        takeoff_velocity_x_mps: COM horizontal (forward, world x) velocity at take-off [m/s].
        takeoff_pitch_rate_rad_s: Base pitch rate (world y) at take-off [rad/s].
        peak_pitch_rate_rad_s: The base pitch rate (world y) of largest magnitude over the
            table measured (the jump's rows: to the apex plus ``sim.apex_margin_s``, where a
            simulated landing starts), with its sign [rad/s].
        peak_pitch_rate_time_s: When it occurs [s].
        sink_depth_m: `standing_com_z_m` minus the lowest COM z before take-off [m].
        peak_power_w: Role -> max |τ q̇| over the ground phase [0, take-off), larger side [W].
        peak_power_flight_w: The same over the flight [take-off, end] [W].
        tiptoe_fraction: Share of the jumping motion (from its start, after the preparatory
            COM shift, to take-off) spent on the tiptoe: toes loaded, both heels unloaded and
            raised by at least ``sim.heel_lift_m`` [-] (the paper plans 0.3).
        heel_penetration_m: Deepest heel-sphere point below the floor (≥ 0) [m].
        zmp_in_support: The ZMP stayed within the loaded contact points (± tolerance) [-].
        max_trunk_pitch_rad: Largest |trunk pitch| (world y) over the table measured [rad].
    """

    status: str
    standing_com_z_m: float
    jump_height_m: float
    apex_rise_m: float
    foot_clearance_m: float
    takeoff_time_s: float
    apex_time_s: float
    flight_time_s: float
    takeoff_velocity_mps: float
    takeoff_velocity_x_mps: float
    takeoff_pitch_rate_rad_s: float
    peak_pitch_rate_rad_s: float
    peak_pitch_rate_time_s: float
    sink_depth_m: float
    peak_power_w: Mapping[str, float]
    peak_power_flight_w: Mapping[str, float]
    tiptoe_fraction: float
    heel_penetration_m: float
    zmp_in_support: bool
    max_trunk_pitch_rad: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (NaN becomes None)."""
        out: dict[str, Any] = {}
        for key, value in self.__dict__.items():
            if isinstance(value, Mapping):
                out[key] = {k: _json_float(v) for k, v in value.items()}
            elif isinstance(value, bool | str):
                out[key] = value
            else:
                out[key] = _json_float(value)
        return out


def _json_float(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


@dataclass(frozen=True)
class MetricInputs:
    """What the metrics need besides the table.

    Attributes:
        status: The run's status.
        takeoff_index: Table row of the take-off, None without flight.
        apex_index: Table row of the apex, None when not reached.
        roles: Pitch role -> (left, right) joint name.
        sites: Sphere site names, in the foot model's order.
        radius_m: Contact sphere radius [m].
        threshold_n: A sphere is loaded above this normal force [N].
        zmp_tolerance_m: Allowed ZMP excursion beyond the loaded points [m].
        raised_sites: The sites of the points the tiptoe raises (the heels).
        tiptoe_points: The point names that stay down on the tiptoe (the toes).
        raised_points: The point names the tiptoe raises.
        jump_start_index: Table row where the jumping motion starts (after the preparation phases).
        heel_lift_m: Heel height above the floor that counts as raised [m].
    """

    status: SimStatus
    takeoff_index: int | None
    apex_index: int | None
    roles: Mapping[str, tuple[str, str]]
    sites: tuple[str, ...]
    radius_m: float
    threshold_n: float
    zmp_tolerance_m: float
    raised_sites: tuple[str, ...]
    tiptoe_points: tuple[str, ...]
    raised_points: tuple[str, ...]
    jump_start_index: int = 0
    heel_lift_m: float = 0.002


def point_load(table: Mapping[str, FloatArray], points: tuple[str, ...]) -> FloatArray:
    """The summed vertical force on the named contact points of both feet [N] (≥ 1 name)."""
    columns = [table[point_force_column(point)] for point in points]
    total = np.array(columns[0], dtype=float)
    for column in columns[1:]:
        total = total + column
    return total


def tiptoe_share(table: Mapping[str, FloatArray], mi: MetricInputs, rows: slice) -> float:
    """Share of ``rows`` on the tiptoe (NaN if empty).

    The tiptoe points loaded, every raised point (both heels) unloaded and lifted.
    """
    raised_z = np.stack([table[f"pos:{s}_z"][rows] for s in mi.raised_sites], axis=1)
    raised = np.all(raised_z - mi.radius_m > mi.heel_lift_m, axis=1)
    tiptoe_load = point_load(table, mi.tiptoe_points)[rows] > mi.threshold_n
    raised_free = point_load(table, mi.raised_points)[rows] <= mi.threshold_n
    on_tiptoe = tiptoe_load & raised_free & raised
    return float(np.mean(on_tiptoe)) if on_tiptoe.size else NAN


def joint_power(table: Mapping[str, FloatArray], joint: str) -> FloatArray:
    """Return |τ q̇| of a joint from the table columns [W]."""
    return np.asarray(np.abs(table[f"tau:{joint}"] * table[f"v:{joint}"]))


def peak_powers(
    table: Mapping[str, FloatArray], roles: Mapping[str, tuple[str, str]], rows: slice
) -> dict[str, float]:
    """Return role -> max over `rows` of |τ q̇|, the larger of left and right [W].

    A role the robot lacks (absent from `roles`) has no joint and no power: NaN.
    """
    out: dict[str, float] = {}
    for role in ROLES:
        if role not in roles:
            out[role] = NAN
            continue
        left, right = roles[role]
        p = np.maximum(joint_power(table, left)[rows], joint_power(table, right)[rows])
        out[role] = float(p.max()) if p.size else NAN
    return out


def zmp_inside(
    table: Mapping[str, FloatArray],
    sites: tuple[str, ...],
    rows: slice,
    threshold_n: float,
    tol_m: float,
) -> bool:
    """Whether the ZMP stayed between the rearmost and foremost loaded contact points."""
    fz = np.stack([table[f"grf:{s}_z"][rows] for s in sites], axis=1)
    x = np.stack([table[f"pos:{s}_x"][rows] for s in sites], axis=1)
    loaded = fz > threshold_n
    zmp = table["zmp_x"][rows]
    ok = np.isfinite(zmp) & loaded.any(axis=1)
    if not ok.any():
        return True
    lo = np.where(loaded, x, np.inf).min(axis=1)[ok]
    hi = np.where(loaded, x, -np.inf).max(axis=1)[ok]
    z = zmp[ok]
    return bool(np.all((z >= lo - tol_m) & (z <= hi + tol_m)))


def compute_metrics(table: Mapping[str, FloatArray], mi: MetricInputs) -> JumpMetrics:
    """Measure the jump from the simulated table.

    Args:
        table: The `sim.csv` columns (motion time from 0, first row after settling).
        mi: Status, take-off/apex rows and the names and thresholds.
    """
    t, com_z = table["t"], table["com_z"]
    n = t.size
    standing = float(com_z[0])
    i_to = mi.takeoff_index if mi.takeoff_index is not None else n
    ground = slice(0, i_to)
    flight = slice(i_to, n)
    raised_z = np.stack([table[f"pos:{s}_z"] for s in mi.raised_sites], axis=1)
    tiptoe = tiptoe_share(table, mi, slice(min(mi.jump_start_index, i_to), i_to))
    rise = height = clearance = apex_t = flight_t = NAN
    to_t = to_v = to_vx = to_w = NAN
    if mi.takeoff_index is not None:
        to_t = float(t[i_to])
        to_v = float(table["com_vz"][i_to])
        to_vx = float(table["com_vx"][i_to])
        to_w = float(table["base_pitch_rate"][i_to])
    pitch_rate = table["base_pitch_rate"]
    i_w = int(np.argmax(np.abs(pitch_rate))) if n else 0
    if mi.apex_index is not None and mi.takeoff_index is not None:
        ia = mi.apex_index
        height = float(com_z[ia]) - standing
        rise = float(com_z[ia] - com_z[i_to])
        bottoms = [float(table[f"pos:{s}_z"][ia]) - mi.radius_m for s in mi.sites]
        clearance = min(bottoms)
        apex_t = float(t[ia])
        flight_t = 2.0 * (apex_t - to_t)
    return JumpMetrics(
        status=mi.status.value,
        standing_com_z_m=standing,
        jump_height_m=height,
        apex_rise_m=rise,
        foot_clearance_m=clearance,
        takeoff_time_s=to_t,
        apex_time_s=apex_t,
        flight_time_s=flight_t,
        takeoff_velocity_mps=to_v,
        takeoff_velocity_x_mps=to_vx,
        takeoff_pitch_rate_rad_s=to_w,
        peak_pitch_rate_rad_s=float(pitch_rate[i_w]) if n else NAN,
        peak_pitch_rate_time_s=float(t[i_w]) if n else NAN,
        sink_depth_m=standing - float(com_z[ground].min()) if i_to > 0 else NAN,
        peak_power_w=peak_powers(table, mi.roles, ground),
        peak_power_flight_w=peak_powers(table, mi.roles, flight),
        tiptoe_fraction=tiptoe,
        heel_penetration_m=max(0.0, float(-(raised_z - mi.radius_m).min())),
        zmp_in_support=zmp_inside(table, mi.sites, slice(0, n), mi.threshold_n, mi.zmp_tolerance_m),
        max_trunk_pitch_rad=float(np.max(np.abs(table["trunk_pitch"]))),
    )


def empty_metrics(status: SimStatus) -> JumpMetrics:
    """Metrics of a run that recorded nothing (diverged while settling): all NaN."""
    nan_roles: dict[str, float] = dict.fromkeys(ROLES, NAN)
    return JumpMetrics(
        status=status.value,
        standing_com_z_m=NAN,
        jump_height_m=NAN,
        apex_rise_m=NAN,
        foot_clearance_m=NAN,
        takeoff_time_s=NAN,
        apex_time_s=NAN,
        flight_time_s=NAN,
        takeoff_velocity_mps=NAN,
        takeoff_velocity_x_mps=NAN,
        takeoff_pitch_rate_rad_s=NAN,
        peak_pitch_rate_rad_s=NAN,
        peak_pitch_rate_time_s=NAN,
        sink_depth_m=NAN,
        peak_power_w=nan_roles,
        peak_power_flight_w=dict(nan_roles),
        tiptoe_fraction=NAN,
        heel_penetration_m=NAN,
        zmp_in_support=False,
        max_trunk_pitch_rad=NAN,
    )
