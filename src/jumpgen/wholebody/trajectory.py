"""Containers of the whole-body resolution: the joint trajectory and its residuals."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from jumpgen.planning.landing import LandingReference
from jumpgen.planning.phase_plan import PhasePlan, SegmentKind

PLAN_FORCES_KEY = "contact_forces_world_n"
"""`JointTrajectory.extras` key of a plan's own contact forces, (n, n_points, 3): the floor's
force on each foot contact point (the foot model's order) at its sphere's lowest point, world
axes [N]. The dynamic resolution writes them; the kinematic method plans no forces."""


@dataclass(frozen=True)
class LimitViolation:
    """A joint that left its range: first time out, and the worst value reached.

    Attributes:
        joint: Joint name (as in the MJCF).
        time_s: First time the joint was outside its range [s].
        value_rad: The farthest value outside the range [rad].
        range_rad: The joint range (lower, upper) [rad].
    """

    joint: str
    time_s: float
    value_rad: float
    range_rad: tuple[float, float]

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "joint": self.joint,
            "time_s": self.time_s,
            "value_rad": self.value_rad,
            "range_rad": list(self.range_rad),
        }


@dataclass(frozen=True)
class SpeedViolation:
    """A joint whose planned rate exceeded its velocity limit: first time over, and the worst.

    Attributes:
        joint: Joint name (as in the MJCF).
        time_s: First time the rate was above the limit [s].
        rate_rad_s: The largest absolute rate reached [rad/s].
        limit_rad_s: The joint's velocity limit (robot spec) [rad/s].
    """

    joint: str
    time_s: float
    rate_rad_s: float
    limit_rad_s: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        return {
            "joint": self.joint,
            "time_s": self.time_s,
            "rate_rad_s": self.rate_rad_s,
            "limit_rad_s": self.limit_rad_s,
        }


@dataclass(frozen=True)
class Residuals:
    """How well the resolved motion meets the references (largest errors over the ground phase).

    Attributes:
        com_max_m: Largest COM position error (x-z norm) [m].
        angular_momentum_max: Largest |L_y - L_y_ref| [kg·m²/s].
        toe_drift_max_m: Largest toe displacement from its initial position [m].
        arm_max_rad: Largest arm joint error against the arm references [rad].
        foot_pitch_max_rad: Largest foot pitch error while the foot task is active [rad].
        sigma_min: Smallest singular value of the COM Jacobian J_G (Eq. 8) [m/rad].
        damping_max: Largest damping λ² used on the COM rows [m²/rad²]: ``wholebody.damping``,
            or `jumpgen.wholebody.kkt.BOUNDED_MIN_DAMPING` when larger and a joint-rate bound
            was active at some step.
        limits_active_s: Time during which a joint rate was held at a velocity or range
            bound (``wholebody.joint_limits = "enforce"``), the COM and secondary rows
            giving way [s].
        joint_limit_violations: Joints that left their range (empty when none).
        joint_speed_violations: Joints whose rate exceeded the velocity limit (empty when none).
        com_max_time_s: When the largest COM error occurs [s] (where the COM task gave way
            most; NaN when not recorded).
    """

    com_max_m: float
    angular_momentum_max: float
    toe_drift_max_m: float
    arm_max_rad: float
    foot_pitch_max_rad: float
    sigma_min: float
    damping_max: float
    limits_active_s: float = 0.0
    joint_limit_violations: tuple[LimitViolation, ...] = ()
    joint_speed_violations: tuple[SpeedViolation, ...] = ()
    com_max_time_s: float = float("nan")

    @property
    def feasible(self) -> bool:
        """Whether every joint stays within its range and its velocity limit."""
        return not self.joint_limit_violations and not self.joint_speed_violations

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form."""
        d = {
            k: float(getattr(self, k))
            for k in (
                "com_max_m",
                "angular_momentum_max",
                "toe_drift_max_m",
                "arm_max_rad",
                "foot_pitch_max_rad",
                "sigma_min",
                "damping_max",
                "limits_active_s",
                "com_max_time_s",
            )
        }
        return {
            **d,
            "joint_limit_violations": [v.to_dict() for v in self.joint_limit_violations],
            "joint_speed_violations": [v.to_dict() for v in self.joint_speed_violations],
        }


@dataclass(frozen=True)
class LandingSummary:
    """The planned landing of a dynamic plan (plan.json ``landing``).

    Attributes:
        touchdown_planned_s: The phase plan's touchdown: the ballistic COM from the resolved
            take-off at the landing posture's COM height [s].
        touchdown_s: The resolved touchdown: the first step after the apex where a foot
            sphere reaches the floor [s].
        touchdown_com_velocity_mps: COM velocity (x, z) there [m/s].
        touchdown_momentum: Centroidal angular momentum there [kg·m²/s].
        lowest_s: End of the absorption (the COM reference's lowest point) [s].
        recovered_s: End of the recovery (the stance COM height) [s].
        end_s: End of the standing [s].
        reference_peak_force_n: The references' largest vertical ground force ``m (g + z̈)``
            [N] (analytic on the absorption).
        reference_peak_force_time_s: Its time [s].
        peak_force_n: The plan's largest total vertical contact force on the landing [N].
        peak_force_time_s: Its time [s].
        body_weight_n: ``m g`` [N].
        com_error_max_m: Largest COM (x, z) tracking error on the landing [m].
        com_error_max_time_s: Its time [s].
        com_gave_way_s: Total time the COM error exceeded `COM_GAVE_WAY_M` on the landing [s].
        com_gave_way_from_s: First such time [s] (NaN: never).
        com_gave_way_to_s: Last such time [s] (NaN: never).
        limits_active_s: Time a torque or braking bound was active on the landing [s].
        tiers_given_way_s: Time a constraint tier was made soft on the landing [s].
        end_com_offset_m: COM x minus its rest target over the support at the end (the
            target moves with the feet, which creep on the soft contact) [m].
        end_com_speed_mps: COM speed at the end [m/s].
        end_momentum: L_y at the end [kg·m²/s].
        torque_ratio_max: Per joint, its largest |τ| on the landing over its limit [-].
    """

    touchdown_planned_s: float
    touchdown_s: float
    touchdown_com_velocity_mps: tuple[float, float]
    touchdown_momentum: float
    lowest_s: float
    recovered_s: float
    end_s: float
    reference_peak_force_n: float
    reference_peak_force_time_s: float
    peak_force_n: float
    peak_force_time_s: float
    body_weight_n: float
    com_error_max_m: float
    com_error_max_time_s: float
    com_gave_way_s: float
    com_gave_way_from_s: float
    com_gave_way_to_s: float
    limits_active_s: float
    tiers_given_way_s: float
    end_com_offset_m: float
    end_com_speed_mps: float
    end_momentum: float
    torque_ratio_max: dict[str, float] = field(default_factory=dict)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (plan.json ``landing``)."""
        out: dict[str, Any] = {}
        for name in self.__dataclass_fields__:
            value = getattr(self, name)
            if isinstance(value, tuple):
                out[name] = [float(x) for x in value]
            elif isinstance(value, dict):
                out[name] = {k: float(x) for k, x in value.items()}
            else:
                out[name] = float(value)
        return out


COM_GAVE_WAY_M = 0.005
"""A landing COM error above this [m] counts as the COM task giving way to the limits."""


@dataclass(frozen=True)
class JointTrajectory:
    """A whole-body joint trajectory sampled at a fixed rate (Pinocchio conventions).

    Attributes:
        t: Time [s], shape (n,).
        q: Pinocchio configurations (base x y z, quaternion x y z w, joints) [m, -, rad], (n, nq).
        v: Pinocchio velocities (base twist in the local frame, joint rates), (n, nv).
        a: Accelerations (finite differences of v), (n, nv).
        state: Reduced sagittal state [x_0, z_0, pitch_0, 6 roles] [m, m, rad, rad], (n, 9).
        state_rate: Its time derivative, (n, 9).
        phase: The phase per sample (`Phase`; ``phase_plan.phases_at(t)``).
        foot_mode: Foot-rule branch active per sample (the phase after take-off).
        joint_names: Joint names in MJCF (= Pinocchio) order.
        joint_q_idx: Index of each joint in ``q``.
        takeoff_time_s: Planned take-off time [s].
        residuals: Errors against the references.
        phase_plan: The phase plan as resolved: the flight from the first flight sample.
        extras: Per-sample diagnostics: ``com_x``, ``com_z``, ``sigma_min``, ``bounded_roles``
            (bit ``j`` set: pitch role ``j`` held at a rate bound) ...
        takeoff_com_world: COM (x, z) at the take-off sample [m].
        takeoff_com_velocity_mps: COM velocity (x, z) over the step after it [m/s].
        landing: The planned landing (None: the plan ends in flight).
        landing_failure: Why a landing that was to be planned was not (its QP infeasible at
            a step: the plan then ends in flight), else None.
        landing_reference: The planned landing's references (touchdown, COM, L_y, posture),
            which the simulation's landing controller follows from the measured touchdown
            (``sim.landing = "controlled"``); None when no landing was planned.
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    state: np.ndarray
    state_rate: np.ndarray
    phase: np.ndarray
    foot_mode: np.ndarray
    joint_names: tuple[str, ...]
    joint_q_idx: tuple[int, ...]
    takeoff_time_s: float
    residuals: Residuals
    phase_plan: PhasePlan
    extras: dict[str, np.ndarray] = field(default_factory=dict)
    takeoff_com_world: tuple[float, float] = (float("nan"), float("nan"))
    takeoff_com_velocity_mps: tuple[float, float] = (float("nan"), float("nan"))
    landing: LandingSummary | None = None
    landing_failure: str | None = None
    landing_reference: LandingReference | None = None

    @property
    def ends_in_flight(self) -> bool:
        """Whether the last segment of the phase plan is a flight (`jumpgen.sim.ServoMotion`)."""
        return self.phase_plan.segments[-1].kind is SegmentKind.FLIGHT

    def mujoco_table(self) -> dict[str, np.ndarray]:
        """Columns of `trajectory.csv`: t, base pose (world, MuJoCo order w x y z), joints."""
        q = self.q
        cols: dict[str, np.ndarray] = {"t": self.t}
        for i, name in enumerate(("base_x", "base_y", "base_z")):
            cols[name] = q[:, i]
        for name, i in (("base_qw", 6), ("base_qx", 3), ("base_qy", 4), ("base_qz", 5)):
            cols[name] = q[:, i]
        for name, i in zip(self.joint_names, self.joint_q_idx, strict=True):
            cols[name] = q[:, i]
        return cols
