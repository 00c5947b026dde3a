"""Is a planned motion physically feasible? Contact and torque checks on its inverse dynamics.

Every ground sample is checked (`check_dynamics`):

* ``pull``: the motion asks for a negative vertical ground force (the floor would have to pull;
  e.g. decelerating the COM on the ground faster than gravity), or a plan's own force at a
  point pulls, either below ``-FORCE_TOLERANCE_N`` (a force of −1e-12 N is a zero);
* ``cop``: the centre of pressure the motion asks for lies outside the loaded contact points,
  or, with a point the tiptoe raises (a heel) down, closer than ``feasibility.cop_margin_m``
  to the rearmost or foremost loaded point, by
  more than the wrench tolerance allows (``F_z`` × distance above
  ``feasibility.wrench_tolerance_n``);
* ``friction``: the contact forces cannot meet the wrench within the friction pyramids
  although the vertical force and the centre of pressure could be, or a plan's own force
  leaves its pyramid (``|f_x|`` or ``|f_y|`` above ``μ f_z`` by more than
  ``FORCE_TOLERANCE_N``; the split of `contact_dynamics` is inside by construction);
* ``torque``: a joint torque beyond its limit (the model's actuator force range), on the
  ground or in flight;
* ``range`` and ``velocity`` (given the trajectory and the joints' `JointLimits`): a joint
  outside its range, or its rate beyond its velocity limit, by more than
  `LIMIT_TOLERANCE` (the tolerance of the trajectory's residuals,
  `jumpgen.wholebody.violations`), on the ground or in flight.
* ``tilt`` (given the trunk's tilt per sample, `TrunkTiltBound`): the trunk tilted from the
  vertical beyond the simulation's fall bound ``sim.fall_tilt_rad`` (the one definition of the
  tilt, `jumpgen.robot.trunk`), on the ground or in flight: the simulation would call the
  robot fallen there however well it tracked the plan.

Given the trajectory, the flight part (the samples with no loaded contact after the last
loaded one; with a planned landing, those up to its touchdown, `PhasePlan.touchdown_s`) is
checked too (the landing's ground samples are checked like the take-off's: pull, cop,
friction, torque):

* ``flight_power``: a joint's power ``|τ ω|`` in flight above its ground-phase peak (the
  larger of its role's left and right joints, as the simulated peaks are taken);
* ``clearance``: a foot contact sphere's lowest point below its take-off height (with a
  planned landing: below the lower of it and its stance height, the floor) (by more than
  `CLEARANCE_TOLERANCE_M`) while the ballistic COM is above its take-off height
  (`ballistic_until_s`): the foot would strike the floor again before the landing.

The ground-phase peaks leave out the take-off sample (its finite-difference acceleration
reaches into the flight), as the planner's power caps do.

Each kind is reported once per joint or once for the contacts: first time, total time and the
worst value, so a plan "says where and why" it cannot be done.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
import numpy.typing as npt

from jumpgen.config.params import FeasibilityParams
from jumpgen.dynamics.contact_dynamics import PlannedDynamics
from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.vocabulary import GRAVITY_M_S2, ViolationKind
from jumpgen.wholebody.trajectory import JointTrajectory

FloatArray = npt.NDArray[np.float64]
COP_MIN_FORCE_SHARE = 0.05
"""The centre of pressure is checked where the vertical force is at least this share of its
largest value in the motion."""
CLEARANCE_TOLERANCE_M = 1e-4
"""A contact point counts as back on the floor this far below its take-off height [m]."""
FORCE_TOLERANCE_N = 1e-6
"""A plan's own contact force may leave its unilateral or pyramid bound by this much [N]
(the dynamic resolution's QP tolerances are 1e-9)."""
POWER_TOLERANCE = 1e-6
"""Relative excess of a flight power over its ground peak that counts as met [-]."""
LIMIT_TOLERANCE = 1e-9
"""A joint may leave its range [rad] or exceed its velocity limit [rad/s] by this much."""
POWER_TOLERANCE_W = 1.0
"""Absolute excess that counts as met [W] (a held joint's ground peak is ~1e-5 W of noise)."""


@dataclass(frozen=True)
class JointLimits:
    """The joints' kinematic limits a plan is checked against.

    Attributes:
        range_rad: Per joint, (lower, upper) [rad], (n, 2).
        velocity_rad_s: Per joint, the velocity limit [rad/s], (n,).
    """

    range_rad: FloatArray
    velocity_rad_s: FloatArray


@dataclass(frozen=True)
class TrunkTiltBound:
    """The trunk's tilt of a plan and the bound it is checked against.

    Attributes:
        tilt_rad: Per sample, the trunk's tilt from the vertical
            (`jumpgen.robot.trunk.trunk_tilts_rad`) [rad], (n,).
        limit_rad: The simulation's fall bound, ``sim.fall_tilt_rad`` [rad].
    """

    tilt_rad: FloatArray
    limit_rad: float


@dataclass(frozen=True)
class DynamicViolation:
    """One way the plan cannot be realised.

    Attributes:
        kind: ``pull``, ``cop``, ``friction``, ``torque``, ``flight_power``, ``clearance``,
            ``range``, ``velocity`` or ``tilt`` (its unit, of ``worst`` and ``limit``:
            `ViolationKind.unit`).
        where: The joint (torque, flight_power, range, velocity), the contact point
            (clearance), ``contacts`` or ``trunk`` (tilt).
        time_s: First time it happens [s].
        duration_s: Total time it happens [s].
        worst: The worst value: the most negative vertical force, required or at a point [N]
            (pull), the farthest distance of the centre of pressure outside the allowed span
            [m] (cop), the largest wrench error or pyramid excess [N] (friction), the largest
            |torque| [N·m] (torque), the largest flight power [W] (flight_power), the deepest
            point below the take-off height [m] (clearance, negative), the farthest angle
            outside the range [rad] (range), the largest |rate| [rad/s] (velocity), the
            largest trunk tilt [rad] (tilt).
        limit: What was allowed (0 N, the margin [m], the tolerance [N], the torque limit,
            the ground-phase peak power [W], 0 m, the range end crossed [rad], the velocity
            limit [rad/s], the fall bound [rad]).
    """

    kind: ViolationKind
    where: str
    time_s: float
    duration_s: float
    worst: float
    limit: float

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (the kind as its plain string)."""
        return {**asdict(self), "kind": str(self.kind)}


@dataclass(frozen=True)
class DynamicFeasibility:
    """The contact and torque checks of a plan.

    Attributes:
        violations: Every violation found (empty: feasible).
        torque_ratio_max: Largest |planned torque| / limit over the motion [-].
        cop_margin_min_m: Smallest distance of the flat-foot centre of pressure inside the
            heel-toe support [m] (negative: outside).
    """

    violations: tuple[DynamicViolation, ...]
    torque_ratio_max: float
    cop_margin_min_m: float

    @property
    def feasible(self) -> bool:
        """Whether the floor and the joints can produce the planned motion."""
        return not self.violations

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready form (``dynamics`` in plan.json)."""
        return {
            "feasible": self.feasible,
            "torque_ratio_max": self.torque_ratio_max,
            "cop_margin_min_m": self.cop_margin_min_m,
            "violations": [v.to_dict() for v in self.violations],
        }


def _violation(
    kind: ViolationKind,
    where: str,
    t: FloatArray,
    mask: npt.NDArray[np.bool_],
    values: FloatArray,
    limit: float,
    worst_is_min: bool = False,
) -> DynamicViolation | None:
    if not mask.any():
        return None
    dt = float(np.median(np.diff(t))) if t.size > 1 else 0.0
    picked = values[mask]
    worst = float(picked.min() if worst_is_min else picked.max())
    return DynamicViolation(kind, where, float(t[mask][0]), float(mask.sum()) * dt, worst, limit)


def cop_outside_m(dyn: PlannedDynamics, margin_m: float) -> FloatArray:
    """How far the required centre of pressure lies outside its allowed span [m] (≤ 0 inside).

    The span is the loaded points' x range; with a raised point of the foot model loaded (a
    heel: a flat foot) it is narrowed by `margin_m` at both ends; on the tiptoe points alone it
    is their line itself. Where the vertical
    force is below `COP_MIN_FORCE_SHARE` of its largest value (just before take-off) the centre
    of pressure means little and is not checked (the wrench error still is).
    """
    n = len(dyn.t)
    out = np.full(n, -np.inf)
    fz = dyn.required_wrench[:, 2]
    min_force = COP_MIN_FORCE_SHARE * float(np.max(fz, initial=0.0))
    for k in range(n):
        loaded = dyn.loaded[k]
        if not loaded.any() or not np.isfinite(dyn.cop_x_m[k]) or fz[k] < min_force:
            continue
        xs = dyn.contact_points_world_m[k, loaded, 0]
        raised_down = bool(loaded[dyn.raised_points].any())
        lo = xs.min() + (margin_m if raised_down else 0.0)
        hi = xs.max() - (margin_m if raised_down else 0.0)
        out[k] = max(lo - dyn.cop_x_m[k], dyn.cop_x_m[k] - hi)
    return out


def point_force_extremes(dyn: PlannedDynamics) -> tuple[FloatArray, FloatArray]:
    """Per sample, the smallest vertical force [N] and the largest pyramid excess [N].

    Over the loaded points: ``min f_z`` (+inf without a loaded point) and
    ``max(|f_x|, |f_y|) − μ f_z`` (−inf without one), the excess positive where a force leaves
    its linearised friction pyramid.
    """
    f = dyn.contact_forces_world_n
    lateral = np.maximum(np.abs(f[:, :, 0]), np.abs(f[:, :, 1])) - dyn.friction * f[:, :, 2]
    fz_min = np.where(dyn.loaded, f[:, :, 2], np.inf).min(axis=1, initial=np.inf)
    excess = np.where(dyn.loaded, lateral, -np.inf).max(axis=1, initial=-np.inf)
    return fz_min, excess


def group_max(
    names: tuple[str, ...], values: FloatArray, groups: Sequence[tuple[str, ...]]
) -> FloatArray:
    """Per joint, the largest value in its group (a role's left and right joints).

    Joints in no group keep their own value.
    """
    index = {n: i for i, n in enumerate(names)}
    out = np.asarray(values, dtype=float).copy()
    for group in groups:
        members = [index[n] for n in group if n in index]
        if members:
            out[members] = out[members].max()
    return out


def flight_samples(
    loaded: npt.NDArray[np.bool_], t: FloatArray | None = None, touchdown_s: float | None = None
) -> npt.NDArray[np.bool_]:
    """(n,) the flight part: the samples after the last one with a loaded contact.

    With a planned landing (``touchdown_s`` [s], the sample times ``t`` [s]) it is the
    samples after the last loaded one before the touchdown, up to the touchdown.
    """
    before = np.ones(len(loaded), dtype=bool)
    if touchdown_s is not None and t is not None:
        before = t < touchdown_s
    ground = np.flatnonzero(loaded.any(axis=1) & before)
    out = np.zeros(len(loaded), dtype=bool)
    if ground.size:
        out[ground[-1] + 1 :] = True
    return out & before


def ballistic_until_s(traj: JointTrajectory) -> float:
    """When the ballistic COM is back at its take-off height: ``t_to + 2 ż_to / g`` [s]."""
    vz = max(float(traj.takeoff_com_velocity_mps[1]), 0.0)
    return float(traj.takeoff_time_s) + 2.0 * vz / GRAVITY_M_S2


def ground_power_peaks_w(
    torques_nm: FloatArray,
    joint_rates_rad_s: FloatArray,
    ground: npt.NDArray[np.bool_],
    joint_names: tuple[str, ...],
    joint_groups: Sequence[tuple[str, ...]],
) -> FloatArray:
    """(n_joints,) each joint's largest |τ ω| on the ground but its last sample [W].

    The larger side: a joint of a group (a role's left and right joints) gets the group's peak.
    """
    idx = np.flatnonzero(ground)[:-1]
    power = np.abs(torques_nm[idx] * joint_rates_rad_s[idx])
    own = power.max(axis=0) if len(power) else np.zeros(len(joint_names))
    return group_max(joint_names, own, joint_groups)


def _flight_violations(
    dyn: PlannedDynamics,
    joint_names: tuple[str, ...],
    traj: JointTrajectory,
    joint_groups: Sequence[tuple[str, ...]],
) -> list[DynamicViolation | None]:
    t = dyn.t
    touchdown = traj.phase_plan.touchdown_s
    flight = flight_samples(dyn.loaded, t, touchdown)
    if not flight.any():
        return []
    rates = traj.v[:, 6:]
    found: list[DynamicViolation | None] = []
    # the ground phase before the take-off (not the landing after the touchdown)
    takeoff_ground = ~flight if touchdown is None else ~flight & (t < touchdown)
    caps = ground_power_peaks_w(
        dyn.joint_torques_nm, rates, takeoff_ground, joint_names, joint_groups
    )
    power = np.abs(dyn.joint_torques_nm * rates)
    for j, name in enumerate(joint_names):
        over = flight & (power[:, j] > caps[j] * (1.0 + POWER_TOLERANCE) + POWER_TOLERANCE_W)
        found.append(
            _violation(ViolationKind.FLIGHT_POWER, name, t, over, power[:, j], float(caps[j]))
        )
    k_to = int(np.flatnonzero(takeoff_ground)[-1])
    z = dyn.contact_points_world_m[:, :, 2]
    floor = z[k_to] if touchdown is None else np.minimum(z[k_to], z[0])
    below = z - floor
    airborne = flight & (t <= ballistic_until_s(traj))
    for i, name in enumerate(dyn.point_names):
        low = airborne & (below[:, i] < -CLEARANCE_TOLERANCE_M)
        found.append(
            _violation(ViolationKind.CLEARANCE, name, t, low, below[:, i], 0.0, worst_is_min=True)
        )
    return found


def limit_violations(
    t: FloatArray, traj: JointTrajectory, joint_names: tuple[str, ...], limits: JointLimits
) -> list[DynamicViolation | None]:
    """Each joint's ``range`` and ``velocity`` violation over the whole trajectory (or None).

    A ``range`` violation's ``worst`` is the farthest angle outside [rad] and its ``limit`` the
    range end it crossed (the end crossed farther, should a joint cross both).
    """
    q, rate = traj.q[:, BASE_NQ:], np.abs(traj.v[:, BASE_NV:])
    found: list[DynamicViolation | None] = []
    for j, name in enumerate(joint_names):
        lo, hi = float(limits.range_rad[j, 0]), float(limits.range_rad[j, 1])
        excess = np.maximum(lo - q[:, j], q[:, j] - hi)
        out = excess > LIMIT_TOLERANCE
        v = _violation(ViolationKind.RANGE, name, t, out, excess, 0.0)
        if v is not None:
            k = int(np.argmax(np.where(out, excess, -np.inf)))
            end = hi if q[k, j] > hi else lo
            v = dataclasses.replace(v, worst=float(q[k, j]), limit=end)
        found.append(v)
        fast = rate[:, j] > limits.velocity_rad_s[j] + LIMIT_TOLERANCE
        found.append(
            _violation(
                ViolationKind.VELOCITY, name, t, fast, rate[:, j], float(limits.velocity_rad_s[j])
            )
        )
    return found


def tilt_violation(t: FloatArray, bound: TrunkTiltBound) -> DynamicViolation | None:
    """The trunk's ``tilt`` violation: tilted beyond the fall bound (None within it)."""
    beyond = bound.tilt_rad > bound.limit_rad
    return _violation(ViolationKind.TILT, "trunk", t, beyond, bound.tilt_rad, bound.limit_rad)


def check_dynamics(
    dyn: PlannedDynamics,
    joint_names: tuple[str, ...],
    torque_limits_nm: FloatArray,
    params: FeasibilityParams,
    trajectory: JointTrajectory | None = None,
    joint_groups: Sequence[tuple[str, ...]] = (),
    joint_limits: JointLimits | None = None,
    tilt: TrunkTiltBound | None = None,
) -> DynamicFeasibility:
    """Check the inverse dynamics of a plan against the floor and the joints' torque limits.

    Args:
        dyn: The plan's contact forces and torques (`plan_dynamics`).
        joint_names: The joints, in the columns' order of ``dyn.joint_torques_nm``.
        torque_limits_nm: Their torque limits [N·m].
        params: Margins and tolerances.
        trajectory: The planned joint trajectory (same samples, joints in the same order);
            given, the flight part is checked too (``flight_power``, ``clearance``).
        joint_groups: Joints whose ground-phase power peaks are shared in the flight check
            (each role's left and right joints, `Robot.role_joint_names`).
        joint_limits: The joints' range and velocity limits; given with ``trajectory``, the
            whole trajectory is checked against them (``range``, ``velocity``).
        tilt: The trunk's tilt per sample and the fall bound; given, checked (``tilt``).

    Returns:
        The violations, the largest torque ratio and the smallest flat-foot CoP margin.
    """
    t = dyn.t
    ground = dyn.loaded.any(axis=1)
    fz = dyn.required_wrench[:, 2]
    error = np.linalg.norm(dyn.wrench_error, axis=1)
    outside = cop_outside_m(dyn, params.cop_margin_m)
    fz_point, excess = point_force_extremes(dyn)
    pull = ground & ((fz < -FORCE_TOLERANCE_N) | (fz_point < -FORCE_TOLERANCE_N))
    # A centre of pressure off its span by d costs the moment F_z d: within the wrench
    # tolerance it is met (the toe line on the tiptoe is held to a fraction of a millimetre).
    moment_off = np.maximum(outside, 0.0) * np.maximum(fz, 0.0)  # unchecked samples: -inf → 0
    cop = ground & ~pull & (moment_off > params.wrench_tolerance_n)
    unmet = ~cop & (error > params.wrench_tolerance_n)  # or a small-F_z CoP
    friction = ground & ~pull & (unmet | (excess > FORCE_TOLERANCE_N))
    found = [
        _violation(ViolationKind.PULL, "contacts", t, pull, np.minimum(fz, fz_point), 0.0, True),
        _violation(ViolationKind.COP, "contacts", t, cop, outside, params.cop_margin_m),
        _violation(
            ViolationKind.FRICTION,
            "contacts",
            t,
            friction,
            np.maximum(error, excess),
            params.wrench_tolerance_n,
        ),
    ]
    ratio = np.abs(dyn.joint_torques_nm) / torque_limits_nm
    for j, name in enumerate(joint_names):
        over = ratio[:, j] > 1.0
        found.append(
            _violation(
                ViolationKind.TORQUE,
                name,
                t,
                over,
                np.abs(dyn.joint_torques_nm[:, j]),
                torque_limits_nm[j],
            )
        )
    if trajectory is not None:
        found.extend(_flight_violations(dyn, joint_names, trajectory, joint_groups))
        if joint_limits is not None:
            found.extend(limit_violations(t, trajectory, joint_names, joint_limits))
    if tilt is not None:
        found.append(tilt_violation(t, tilt))
    raised_down = ground & dyn.loaded[:, dyn.raised_points].any(axis=1)
    flat_margin = params.cop_margin_m - outside[raised_down] if raised_down.any() else np.array([])
    return DynamicFeasibility(
        violations=tuple(v for v in found if v is not None),
        torque_ratio_max=float(ratio.max()) if ratio.size else 0.0,
        cop_margin_min_m=float(flat_margin.min()) if flat_margin.size else float("nan"),
    )
