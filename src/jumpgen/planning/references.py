"""Task-space references of one scenario on ``[0, t_takeoff]`` (§II-B to §II-E)."""

from __future__ import annotations

import dataclasses
import logging
from collections.abc import Sequence
from dataclasses import dataclass
from typing import cast

import numpy as np

from jumpgen.config.params import JumpgenConfig
from jumpgen.errors import PlanError
from jumpgen.planning.angular_momentum import (
    Anchor,
    MomentumTrajectory,
    ZmpRampMomentum,
    zmp_x_from_momentum,
)
from jumpgen.planning.arm import ArmReference, arm_fixed, arm_swing
from jumpgen.planning.body import ArmHeightTrajectory, PlanningBody
from jumpgen.planning.com_forward import com_forward
from jumpgen.planning.phase_plan import ContactNames, Pause, PhasePlan, make_events, plan_phases
from jumpgen.planning.scenarios import Scenario
from jumpgen.planning.slip import ArmLoad, SlipSolution, solve_slip
from jumpgen.planning.spline import PiecewiseQuintic
from jumpgen.planning.trajectory import (
    DelayedTrajectory,
    FloatArray,
    PausedTrajectory,
    Trajectory,
    WindowedTrajectory,
)

log = logging.getLogger(__name__)
REST_TOLERANCE = 1e-9
"""Largest reference rate, acceleration or angular momentum where a pause may go (SI units)."""


@dataclass(frozen=True)
class TakeoffVelocity:
    """COM velocity at take-off.

    Attributes:
        vx: Horizontal [m/s].
        vz: Vertical [m/s].
    """

    vx: float
    vz: float


@dataclass(frozen=True)
class References:
    """Everything the whole-body layer tracks, every trajectory on ``[0, t_takeoff]``.

    Attributes:
        scenario: The scenario planned.
        phase_plan: The phases: segments, their contacts and the jump's event times [s].
        com_x: COM x, world [m].
        com_z: COM z, world [m].
        L_y: Centroidal angular momentum about +y [kg·m²/s].
        shoulder: Shoulder pitch [rad].
        elbow: Elbow pitch [rad].
        foot_pitch: Planned foot pitch, 0 until the tiptoe start, then a quintic to
            ``foot.tiptoe_pitch_rad`` at take-off [rad] (heel up > 0).
        slip: The SLIP solution behind ``com_z``.
        takeoff_velocity: COM velocity at take-off [m/s].
        zmp_x_m: ZMP x held on the tiptoe, ``toe_x - zmp_margin`` [m].
    """

    scenario: Scenario
    phase_plan: PhasePlan
    com_x: Trajectory
    com_z: Trajectory
    L_y: Trajectory
    shoulder: Trajectory
    elbow: Trajectory
    foot_pitch: Trajectory
    slip: SlipSolution
    takeoff_velocity: TakeoffVelocity
    zmp_x_m: float


def _slip_for(
    body: PlanningBody, cfg: JumpgenConfig, scenario: Scenario, swing: ArmReference | None
) -> SlipSolution:
    arm = None
    if scenario.arm_in_slip and swing is not None:
        arm = ArmLoad(body.arm.mass_kg, ArmHeightTrajectory(body.arm, swing.shoulder, swing.elbow))
    return solve_slip(body.mass_kg, body.com_z_m, cfg.slip, arm)


def _window(t_end: float, *trajs: Trajectory) -> list[Trajectory]:
    return [WindowedTrajectory(tr, 0.0, t_end) for tr in trajs]


def _momentum(
    body: PlanningBody, cfg: JumpgenConfig, slip: SlipSolution, d_m: float, t_tiptoe: float
) -> Trajectory:
    """The planned ``L_y`` of the jump proper, by ``tiptoe.momentum_profile``.

    On the tiptoe (from ``t_tiptoe`` [s]) the ZMP is ``d_m`` [m] ahead of the COM.
    """
    if cfg.tiptoe.momentum_profile == "zmp_ramp":
        return ZmpRampMomentum(body.mass_kg, slip.trajectory, d_m, t_tiptoe)
    anchor = cast(Anchor, cfg.tiptoe.momentum_anchor)
    return MomentumTrajectory(body.mass_kg, slip.trajectory, d_m, t_tiptoe, anchor)


def plan_references(
    body: PlanningBody, cfg: JumpgenConfig, scenario: Scenario, pauses: Sequence[Pause] = ()
) -> References:
    """Plan COM, angular momentum, arm and foot references of a scenario.

    No Swing: arms fixed at the initial keyframe, Eq. 1. Add Swing: the No Swing COM and
    ``L_y`` with the arm swing references. Arm Swing: Eq. 2 with the swing.

    Args:
        body: Plain numbers about the robot.
        cfg: The configuration (slip, tiptoe, arm, foot sections).
        scenario: Which scenario.
        pauses: Segments to insert into the phase plan, in order, each where the motion is at
            rest (`PhasePlan.with_pause`): the references hold still through them.

    Returns:
        The references.

    Raises:
        ConfigError: An arm keyframe is outside the joint range.
        PlanError: No take-off is reached, or a pause falls where the motion is not at rest.
    """
    # No Swing reads only the initial keyframes: its run does not depend on the swing's
    swing = arm_swing(cfg.arm, body) if scenario.swings_arms else None
    slip = _slip_for(body, cfg, scenario, swing)
    d = cfg.tiptoe.com_shift_s  # the jump proper starts after the preparatory COM shift
    events = make_events(slip.t_lowest + d, slip.t_takeoff + d, cfg.tiptoe.fraction, d)
    names = ContactNames(body.contact_names, body.tiptoe_names)
    plan = plan_phases(events, names, cfg.wholebody.flight_duration_s)
    t_tiptoe, t_takeoff = plan.t_tiptoe, plan.t_takeoff
    arms = swing if swing is not None else arm_fixed(cfg.arm, body, slip.t_takeoff)
    zmp_x = body.toe_x_m - cfg.tiptoe.zmp_margin_m
    com_x = com_forward(body, cfg.tiptoe, d if d > 0 else t_tiptoe)
    L_jump = _momentum(body, cfg, slip, zmp_x - com_x.pos(t_tiptoe), t_tiptoe - d)
    foot = PiecewiseQuintic((0.0, t_tiptoe, t_takeoff), (0.0, 0.0, cfg.foot.tiptoe_pitch_rad))
    com_z, L_y, sh_d, el_d = (
        DelayedTrajectory(tr, d) for tr in (slip.trajectory, L_jump, arms.shoulder, arms.elbow)
    )
    cx, sh, el = _window(t_takeoff, com_x, sh_d, el_d)
    refs = References(
        scenario,
        plan,
        cx,
        com_z,
        L_y,
        sh,
        el,
        foot,
        slip,
        TakeoffVelocity(cx.vel(t_takeoff), slip.v_takeoff),
        zmp_x,
    )
    for pause in pauses:
        refs = paused(refs, pause)
    _warn_zmp(refs, body)
    return refs


def paused(refs: References, pause: Pause) -> References:
    """The references with ``pause`` inserted into their phase plan, holding still through it.

    Raises:
        PlanError: The motion is not at rest at ``pause.at_s`` (a reference moves, or the
            angular momentum is not zero, beyond `REST_TOLERANCE`).
    """
    trajectories = {
        "com_x": refs.com_x,
        "com_z": refs.com_z,
        "L_y": refs.L_y,
        "shoulder": refs.shoulder,
        "elbow": refs.elbow,
        "foot_pitch": refs.foot_pitch,
    }
    for name, tr in trajectories.items():
        s = tr.sample(np.array([pause.at_s]))
        moving = max(abs(float(s.vel[0])), abs(float(s.acc[0])))
        if name == "L_y":
            moving = max(moving, abs(float(s.pos[0])))
        if moving > REST_TOLERANCE:
            raise PlanError(
                f"{refs.scenario.key}: a {pause.phase} pause at t = {pause.at_s:.4f} s needs the "
                f"motion at rest, but {name} moves there ({moving:.3g})"
            )
    held = {k: PausedTrajectory(tr, pause.at_s, pause.duration_s) for k, tr in trajectories.items()}
    return dataclasses.replace(
        refs,
        phase_plan=refs.phase_plan.with_pause(pause),
        com_x=held["com_x"],
        com_z=held["com_z"],
        L_y=held["L_y"],
        shoulder=held["shoulder"],
        elbow=held["elbow"],
        foot_pitch=held["foot_pitch"],
    )


def planned_zmp_x(refs: References, ts: FloatArray) -> FloatArray:
    """ZMP x [m] implied by the planned COM and ``L_y`` at times ``ts`` [s] (Eq. 3 inverted)."""
    m = refs.slip.trajectory._m
    x, z = refs.com_x.sample(ts), refs.com_z.sample(ts)  # com_z is the delayed SLIP
    return zmp_x_from_momentum(m, x.pos, z.pos, x.acc, z.acc, refs.L_y.vel(ts))


def _warn_zmp(refs: References, body: PlanningBody) -> None:
    ts = np.linspace(0.0, refs.phase_plan.t_tiptoe, 200, endpoint=False)
    zmp = planned_zmp_x(refs, ts)
    lo, hi = float(zmp.min()), float(zmp.max())
    if lo < body.heel_x_m or hi > body.toe_x_m:
        log.warning(
            "%s: planned ZMP before the tiptoe spans [%.3f, %.3f] m, outside the "
            "support [%.3f, %.3f] m",
            refs.scenario.key,
            lo,
            hi,
            body.heel_x_m,
            body.toe_x_m,
        )


def table_times(t_takeoff: float, rate_hz: float) -> FloatArray:
    """Times ``k / rate_hz`` up to take-off, with ``t_takeoff`` itself as the last row [s]."""
    ts = np.arange(int(np.floor(t_takeoff * rate_hz)) + 1) / rate_hz
    return ts if np.isclose(ts[-1], t_takeoff, atol=1e-12) else np.append(ts, t_takeoff)


def references_table(refs: References, rate_hz: float) -> dict[str, np.ndarray]:
    """Columns of the references sampled at ``rate_hz`` [Hz], for CSV writing.

    Columns: t [s], com_x, com_z [m], com_vx, com_vz [m/s], L_y [kg·m²/s], shoulder_pitch,
    elbow_pitch, foot_pitch [rad], phase (str). The last row is take-off (the flight
    segment of the phase plan).
    """
    ts = table_times(refs.phase_plan.t_takeoff, rate_hz)
    return {
        "t": ts,
        "com_x": refs.com_x.pos(ts),
        "com_z": refs.com_z.pos(ts),
        "com_vx": refs.com_x.vel(ts),
        "com_vz": refs.com_z.vel(ts),
        "L_y": refs.L_y.pos(ts),
        "shoulder_pitch": refs.shoulder.pos(ts),
        "elbow_pitch": refs.elbow.pos(ts),
        "foot_pitch": refs.foot_pitch.pos(ts),
        "phase": refs.phase_plan.phases_at(ts),
    }
