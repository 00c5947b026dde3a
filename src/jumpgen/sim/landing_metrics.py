"""Landing measurements, from the simulated table after the touchdown (`LandingMetrics`)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from jumpgen.results.schema import joint_columns, point_force_column
from jumpgen.vocabulary import GRAVITY_M_S2

FloatArray = npt.NDArray[np.float64]
NAN = float("nan")


@dataclass(frozen=True)
class LandingInputs:
    """What the landing metrics need besides the table.

    Attributes:
        touchdown_index: Table row of the measured touchdown (None: no touchdown).
        standstill_s: Motion time the standstill started (NaN: not landed) [s].
        mass_kg: The simulated robot's mass [kg].
        points: The foot point names (``grf_<point>_z`` columns).
        torque_limits_nm: Joint name -> torque limit [N·m] (the robot spec's).
        force_range_nm: Joint name -> its actuator's force range [N·m] (saturation).
        stance_pitch_rad: Base pitch standing [rad].
        given_way_share: Share of the control periods where a limit tier was made soft.
        largest_com_error_m: The controller's largest COM task error [m].
    """

    touchdown_index: int | None
    standstill_s: float
    mass_kg: float
    points: tuple[str, ...]
    torque_limits_nm: Mapping[str, float]
    force_range_nm: Mapping[str, float]
    stance_pitch_rad: float
    given_way_share: float
    largest_com_error_m: float


@dataclass(frozen=True)
class LandingMetrics:
    """What the simulation measured from the touchdown to the end of the run.

    Attributes:
        touchdown_time_s: The measured touchdown (first foot sphere on the floor after the
            apex, the controller's start) [s].
        touchdown_velocity_mps: COM vertical velocity at the touchdown [m/s].
        touchdown_velocity_x_mps: COM horizontal velocity at the touchdown [m/s].
        peak_force_bw: Largest total vertical ground force over the body weight [-].
        peak_force_time_s: When it occurs [s].
        time_to_standstill_s: From the touchdown to the start of the standstill (NaN when it
            did not land) [s].
        peak_power_w: Joint -> max |τ q̇| after the touchdown [W].
        peak_torque_nm: Joint -> max |τ| after the touchdown [N·m].
        torque_share: Joint -> ``peak_torque_nm`` over its torque limit [-].
        saturated_share: Share of the samples after the touchdown with some actuator at its
            force range (within 0.1 %) [-].
        com_drift_m: COM x at the end minus at the touchdown [m].
        foot_slide_m: Largest horizontal move of a foot point from the touchdown to the end [m].
        max_base_pitch_rad: Largest |base pitch − stance pitch| after the touchdown [rad].
        given_way_share: Share of the control periods where the controller's limit tiers gave
            way (a torque, braking or contact row made soft) [-].
        largest_com_error_m: The controller's largest COM (x, z) task error [m].
    """

    touchdown_time_s: float
    touchdown_velocity_mps: float
    touchdown_velocity_x_mps: float
    peak_force_bw: float
    peak_force_time_s: float
    time_to_standstill_s: float
    peak_power_w: Mapping[str, float]
    peak_torque_nm: Mapping[str, float]
    torque_share: Mapping[str, float]
    saturated_share: float
    com_drift_m: float
    foot_slide_m: float
    max_base_pitch_rad: float
    given_way_share: float
    largest_com_error_m: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (NaN becomes None)."""
        out: dict[str, Any] = {}
        for key, value in self.__dict__.items():
            if isinstance(value, Mapping):
                out[key] = {k: _json(v) for k, v in value.items()}
            else:
                out[key] = _json(value)
        return out


def _json(x: float) -> float | None:
    return None if not math.isfinite(x) else float(x)


def table_base_pitch(table: Mapping[str, FloatArray]) -> FloatArray:
    """Base pitch about world y from the table's quaternion (w x y z) [rad]."""
    w, x, y, z = (np.asarray(table[f"base_q{c}"]) for c in "wxyz")
    r02 = 2.0 * (x * z + w * y)
    r22 = 1.0 - 2.0 * (x * x + y * y)
    return np.asarray(np.arctan2(r02, r22))


def landing_metrics(table: Mapping[str, FloatArray], li: LandingInputs) -> LandingMetrics | None:
    """The landing's measurements (None without a touchdown)."""
    k = li.touchdown_index
    n = len(table["t"])
    if k is None or k >= n:
        return None
    rows = slice(k, n)
    t = np.asarray(table["t"])
    force = sum(np.asarray(table[point_force_column(p)], dtype=float) for p in li.points)
    force = np.asarray(force)[rows]
    peak = int(np.argmax(force))
    power, torque, share = {}, {}, {}
    saturated = np.zeros(n - k, dtype=bool)
    for joint, limit in li.torque_limits_nm.items():
        _, v_col, tau_col = joint_columns(joint)
        tau, qd = np.asarray(table[tau_col])[rows], np.asarray(table[v_col])[rows]
        power[joint] = float(np.max(np.abs(tau * qd)))
        torque[joint] = float(np.max(np.abs(tau)))
        share[joint] = torque[joint] / limit if limit > 0 else NAN
        bound = li.force_range_nm.get(joint, math.inf)
        saturated |= np.abs(tau) >= 0.999 * bound
    pitch = np.abs(table_base_pitch(table)[rows] - li.stance_pitch_rad)
    slide = 0.0
    for col in (c for c in table if c.startswith("pos:") and c.endswith("_x")):
        x = np.asarray(table[col])[rows]
        slide = max(slide, float(np.max(np.abs(x - x[0]))))
    standstill = li.standstill_s - float(t[k]) if math.isfinite(li.standstill_s) else NAN
    return LandingMetrics(
        touchdown_time_s=float(t[k]),
        touchdown_velocity_mps=float(table["com_vz"][k]),
        touchdown_velocity_x_mps=float(table["com_vx"][k]),
        peak_force_bw=float(force[peak]) / (li.mass_kg * GRAVITY_M_S2),
        peak_force_time_s=float(t[k + peak]),
        time_to_standstill_s=standstill,
        peak_power_w=power,
        peak_torque_nm=torque,
        torque_share=share,
        saturated_share=float(np.mean(saturated)),
        com_drift_m=float(table["com_x"][n - 1] - table["com_x"][k]),
        foot_slide_m=slide,
        max_base_pitch_rad=float(np.max(pitch)),
        given_way_share=li.given_way_share,
        largest_com_error_m=li.largest_com_error_m,
    )
