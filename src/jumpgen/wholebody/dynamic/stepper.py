"""The dynamic resolution's time loop: one QP per step, semi-implicit Euler, the take-off event.

From the stance at rest, every ``1 / wholebody.rate_hz``: the closed contact points are those
of the phase plan's segment (none after the take-off), the tasks get their targets, the QP
(`qp.StepQP`) gives ``x = [q̈, f]``, and ``v ← v + q̈ Δt``, ``q ← q ⊕ v Δt``
(`pin.integrate`). Take-off is the first step after the lowest point whose vertical contact
forces sum to at most ``dynamic.takeoff_force_n``, or where one of the points the phase plan
keeps down to the take-off (a toe) carries no more than that (one foot has left the floor;
`DynamicStepper.foot_off`); that step is solved again without contacts. Else it is the
planned take-off, the contacts still pushing. With MuJoCo's soft law, a
closed point that the phase plan opens later on the ground (a heel before the tiptoe start) is
held on the floor until then (`DynamicStepper._held_down`). The flight (the same QP
without contacts: the equation of motion conserves the momentum) returns the joints to the
stance within their limits for ``wholebody.flight_duration_s``.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pinocchio as pin

from jumpgen.config import JumpgenConfig
from jumpgen.errors import WholeBodyError
from jumpgen.planning.landing import LandingReference
from jumpgen.planning.phase_plan import PhasePlan, SegmentKind
from jumpgen.robot.model import BASE_NV
from jumpgen.vocabulary import Phase
from jumpgen.wholebody.dynamic.constraints import ContactTransition, Equality
from jumpgen.wholebody.dynamic.constraints.soft_contact import (
    OPEN_TOLERANCE_M,
    SoftContactAcceleration,
)
from jumpgen.wholebody.dynamic.landing import (
    FLIGHT_FOOT_PITCH_RAD,
    MAX_FLIGHT_S,
    LandingInfeasibleError,
    landing_reference,
    planned_touchdown_s,
    posture_ramp,
    touchdown_rule,
)
from jumpgen.wholebody.dynamic.qp import CostRows, StepQP
from jumpgen.wholebody.dynamic.references import DynamicReferences
from jumpgen.wholebody.dynamic.setup import DynamicSetup
from jumpgen.wholebody.dynamic.tasks import AccelerationTask
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

logger = logging.getLogger(__name__)
#: Share of the ground-phase peak power a joint may deliver in flight (below the check's 1).
FLIGHT_POWER_SHARE = 0.98
#: A limit row counts as active within this of its bound (in its unit).
ACTIVE_TOL = 1e-6
#: A soft point held down nears the floor's margin at most at its distance over this [s].
HELD_APPROACH_S = 0.005
#: Inequality tiers of a ground step (contacts, torque, braking) that must hold for the step
#: to be met; the trunk's tilt (`TrunkTilt`) follows them as the last tier of every step.
TIERS_GROUND = 3


@dataclass(frozen=True)
class DynamicRun:
    """The integrated motion, one row per step.

    Attributes:
        t: Time [s], (n,).
        q: Configurations, (n, nq).
        v: Velocities, (n, nv).
        a: The QP's accelerations, (n, nv).
        forces: Per robot contact point the floor's force, world [N], (n, n_points, 3).
        torques: Joint torques [N·m], (n, n_joints).
        com: COM (x, y, z) [m], (n, 3).
        com_error: The COM task's (x, z) error [m], (n, 2) (NaN in flight).
        L_y: Centroidal L_y [kg·m²/s], (n,).
        L_y_error: Against the reference [kg·m²/s], (n,) (NaN in flight).
        arm_error: Largest arm joint error [rad], (n,) (NaN in flight).
        foot_error: Largest foot pitch error while the foot task is on [rad] (NaN elsewhere).
        closed: (n, n_points) which points were closed.
        contact_drift: Largest displacement of a closed point from where it closed [m], (n,).
        limit_active: (n,) whether a torque or braking row was active.
        tiers_kept: (n,) how many constraint tiers held (all: 4 on the ground before the
            take-off, 5 in flight, the trunk's tilt the last; 3 on a planned landing).
        equality_residual: (n,) largest error of the hard equalities.
        takeoff_index: Index of the first flight step.
        touchdown_index: Index of the first landing step (-1: the plan ends in flight).
        landing: The landing's references, planned at the touchdown (None without one).
        touchdown_planned_s: The phase plan's touchdown, the ballistic COM from take-off at
            the landing posture's COM height [s] (NaN without a landing).
        touchdown_left_out_s: With ``until_touchdown`` (`integrate`), the time of the
            touchdown step the plan stops before [s] (NaN: none left out).
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    forces: np.ndarray
    torques: np.ndarray
    com: np.ndarray
    com_error: np.ndarray
    L_y: np.ndarray
    L_y_error: np.ndarray
    arm_error: np.ndarray
    foot_error: np.ndarray
    closed: np.ndarray
    contact_drift: np.ndarray
    limit_active: np.ndarray
    tiers_kept: np.ndarray
    equality_residual: np.ndarray
    takeoff_index: int
    touchdown_index: int = -1
    landing: LandingReference | None = None
    touchdown_planned_s: float = float("nan")
    touchdown_left_out_s: float = float("nan")


class _Step(NamedTuple):
    """One solved step: its terms, the QP's solution and the tasks' errors."""

    terms: StepTerms
    x: np.ndarray
    torques: np.ndarray
    tiers: int
    residual: float
    active: bool
    com_error: np.ndarray
    L_error: float
    arm_error: float
    foot_error: float


class DynamicStepper:
    """Steps one resolution (`DynamicSetup`) along its references and phase plan."""

    def __init__(
        self,
        setup: DynamicSetup,
        refs: DynamicReferences,
        plan: PhasePlan,
        transition_s: float = 0.0,
    ) -> None:
        self.s, self.refs, self.plan = setup, refs, plan
        # the closed points of every segment, and the segment of every reference sample
        self._segment_points = [
            ()
            if seg.kind is not SegmentKind.GROUND
            else tuple(i for i, n in enumerate(setup.point_names) if n in seg.contacts)
            for seg in plan.segments
        ]
        self._segment_of = plan.index_at(refs.t)
        self._openings = self._ground_openings()
        self.transition = ContactTransition(transition_s, self._openings)
        self._dt = float(refs.t[1] - refs.t[0]) if len(refs.t) > 1 else 0.0
        self._last_fz: dict[int, float] = {}

        self._qp = StepQP()  # the QP's arrays, allocated once per problem shape
        # what the steps read, gathered once: the arm references per arm-task row (n, rows),
        # the stance targets of the held joints, the posture and the flight's return, ε and
        # whether the foot task is on per contact set
        arm = (refs.shoulder, refs.elbow)
        n_arm = (len(refs.t), 0)
        self._arm_ref = tuple(
            np.stack([getattr(arm[i], level) for i in setup.arm_roles], axis=1)
            if len(setup.arm_roles)
            else np.zeros(n_arm)
            for level in ("pos", "vel", "acc")
        )
        held = [t for t in (setup.hold, setup.posture, setup.flight) if t is not None]
        self._stance = {id(t): t.stance_target(setup.q0) for t in held}
        self._regularisation: dict[int, np.ndarray] = {}
        self._foot_free_of: dict[tuple[int, ...], bool] = {}
        #: The landing's references once the touchdown has planned them (else None).
        self.landing: LandingReference | None = None
        self.lands = False  # whether the flight brakes toward the landing (set by integrate)
        #: The landing posture task's ramp from the lowest point (``landing.stance_ramp_s``).
        self.posture_ramp_s = 1.0
        self._support_x: float | None = None  # the feet's mean x at the touchdown [m]
        self._posture_of = np.asarray(setup.posture.v_idx) - BASE_NV
        self._arm_of = np.asarray(setup.arm.v_idx) - BASE_NV

    def _ground_openings(self) -> dict[int, float]:
        """Per contact point, the first time it opens while the next segment is on the ground."""
        out: dict[int, float] = {}
        segs, points = self.plan.segments, self._segment_points
        for s in range(len(segs) - 1):
            if segs[s + 1].kind is not SegmentKind.GROUND:
                continue
            for p in points[s]:
                if p not in points[s + 1]:
                    out.setdefault(p, segs[s + 1].t_start_s)
        return out

    def foot_off(self, closed: tuple[int, ...], fz_n: np.ndarray, threshold_n: float) -> bool:
        """Whether a closed point the phase plan keeps down to the take-off carries no force.

        Such a point (a toe on the tiptoe) unloaded to ``threshold_n`` [N] or below while the
        others still push means one foot has left the floor: the plan would push on with the
        other foot alone, its leg's torques doubled for the steps left to the take-off.
        """
        return any(
            p not in self._openings and float(fz_n[i]) <= threshold_n for i, p in enumerate(closed)
        )

    def closed_at(self, k: int) -> tuple[int, ...]:
        """The robot's contact points (indices) the phase plan closes at reference sample ``k``."""
        return self._segment_points[int(self._segment_of[k])]

    def _ground_tasks(self, k: int, terms: StepTerms) -> list[AccelerationTask]:
        s, r = self.s, self.refs
        s.com.set_target(r.com.pos[k], r.com.vel[k], r.com.acc[k])
        momentum: AccelerationTask = s.momentum
        if self.lands and s.takeoff_momentum is not None and self._on_tiptoe(k):
            # toward the landing: the tiptoe takes off without the arm swing's turn (L_y → 0)
            s.takeoff_momentum.set_target(0.0, 0.0)
            momentum = s.takeoff_momentum
        else:
            s.momentum.set_target(float(r.L_y.pos[k]), float(r.L_y.vel[k]))
        pos, vel, acc = self._arm_ref
        s.arm.set_target(pos[k], vel[k], acc[k])
        arm_task: AccelerationTask = s.arm
        if s.hand is not None:  # the hands' paths instead (the joints' error still recorded)
            s.hand.set_target(pos[k], vel[k], acc[k])
            arm_task = s.hand
        tasks: list[AccelerationTask] = [s.com, momentum, arm_task]
        if s.trunk is not None:
            tasks.append(s.trunk)
        free = self._foot_free_of.get(terms.closed)
        if free is None:
            free = self._foot_free_of[terms.closed] = self._foot_free(terms.closed)
        if free:
            f = r.foot_pitch
            s.foot.set_target(float(f.pos[k]), float(f.vel[k]), float(f.acc[k]))
            tasks.append(s.foot)
        return tasks

    def _on_tiptoe(self, k: int) -> bool:
        """Whether reference sample ``k`` is on the tiptoe (heels raised, to the take-off)."""
        return self.plan.segments[int(self._segment_of[k])].phase is Phase.TIPTOE

    def _arm_joint_error(self, terms: StepTerms, flight: bool) -> np.ndarray | None:
        """The arm joints' error [rad] while the hand task tracks the arm (None in flight)."""
        if flight or self.s.hand is None:
            return None
        return self.s.arm.compute_error(terms).error

    def _foot_free(self, closed: tuple[int, ...]) -> bool:
        """Whether a raised point of a foot is open while the foot is on the ground."""
        raised = self.s.raised
        return bool(closed) and any(raised[i] and i not in closed for i in range(len(raised)))

    def _common_tasks(self, flight: bool) -> list[AccelerationTask]:
        s = self.s
        tasks: list[AccelerationTask] = [s.lateral, s.symmetry, s.effort]
        if s.hold is not None:
            s.hold.set_target(*self._stance[id(s.hold)])
            tasks.append(s.hold)
        posture = s.flight if flight else s.posture
        posture.set_target(*self._stance[id(posture)])
        tasks.append(posture)
        if flight and self.lands:  # toward the landing: the feet under the COM, flat
            s.landing_foot.set_target(FLIGHT_FOOT_PITCH_RAD, 0.0, 0.0)
            tasks += [s.landing_feet, s.landing_foot]
        elif flight:  # the feet keep their take-off pitch: the heels do not swing down
            s.foot.set_target(float(self.refs.foot_pitch.pos[-1]), 0.0, 0.0)
            tasks.append(s.foot)
        return tasks

    def _landing_tasks(
        self, t_s: float, terms: StepTerms, touching: np.ndarray
    ) -> list[AccelerationTask]:
        """The landing's tasks at ``t_s`` [s]: COM, L_y → 0, arms → stance, flat feet.

        ``touching``: the closed points on the floor (`_touching`).
        """
        s, ref = self.s, self.landing
        assert ref is not None
        ts = np.array([t_s])  # the planned references; x follows the feet
        com, L = ref.com(ts), ref.momentum(ts)
        # over the support as it is: the soft contact creeps a few millimetres under load
        pos = com.pos[0].copy()
        support_x = float(np.mean(terms.contact_position[:, 0]))
        if self._support_x is None:
            self._support_x = support_x
        pos[0] += support_x - self._support_x
        s.com.set_target(pos, com.vel[0], com.acc[0])
        s.landing_momentum.set_target(float(L.pos[0]), float(L.vel[0]))
        posture = ref.posture(ts)
        pos, vel, acc = posture.pos[0], posture.vel[0], posture.acc[0]
        arm = self._arm_of
        s.arm.set_target(pos[arm], vel[arm], acc[arm])
        tasks: list[AccelerationTask] = [s.com, s.landing_momentum, s.arm]
        share = posture_ramp(ref, self.posture_ramp_s, t_s)
        if s.landing_posture is not None and share > 0.0:  # from the lowest point: the stance
            s.landing_posture.set_share(share)
            s.landing_posture.set_target(pos, vel, acc)
            tasks.append(s.landing_posture)
        if s.landing_base is not None and share > 0.0:  # the base's pitch to the stance's
            s.landing_base.set_share(share)
            tasks.append(s.landing_base)
        if len(touching) < len(terms.closed):  # a point still above the floor:
            # the foot comes down flat (once all are down the floor holds it, and its forces
            # move the centre of pressure only as the sole tilts in the soft floor)
            s.landing_foot.set_target(FLIGHT_FOOT_PITCH_RAD, 0.0, 0.0)
            tasks.append(s.landing_foot)
        if s.trunk is not None:
            tasks.append(s.trunk)
        return tasks

    def _touching(self, terms: StepTerms) -> np.ndarray:
        """The closed points (rows) on the floor.

        All of them with the rigid law; with the soft law those within its margin (a heel
        above the floor carries no force).
        """
        law = self.s.contact
        n = len(terms.closed)
        if not isinstance(law, SoftContactAcceleration):
            return np.arange(n)
        return np.array(
            [
                i
                for i, p in enumerate(terms.closed)
                if law.distance(terms, i) <= law.parameters[p].margin_m + OPEN_TOLERANCE_M
            ],
            dtype=int,
        )

    def _landing_posture(self, t_s: float) -> None:
        """The posture regulariser's target on the landing: the blend to the stance."""
        assert self.landing is not None
        p = self.landing.posture(np.array([t_s]))
        j = self._posture_of
        self.s.posture.set_target(p.pos[0][j], p.vel[0][j], p.acc[0][j])

    def _held_down(self, terms: StepTerms, t_s: float) -> Constraint:
        """A soft point the phase plan opens later on the ground stays on the floor until then.

        With MuJoCo's soft law a closed point may drift above the floor, where it carries no
        force (a heel rising before the tiptoe start): its foot's centre of pressure is then
        held a margin inside a support it no longer has, which only zero force meets, and the
        plan would take off there. Until the phase plan opens it (the heels at the tiptoe
        start) such a point nears the floor's margin at most at its distance over
        `HELD_APPROACH_S`: ``ṙ⁺ = J_n v + Δt (J_n q̈ + J̇_n v) ≤ (margin − r) / T``.
        """
        law, lay = self.s.contact, terms.layout
        # the closed points' indices (in ``terms.closed``) held down: not those opening only
        # at the take-off or already due to open
        held = [i for i, p in enumerate(terms.closed) if t_s < self._openings.get(p, -np.inf)]
        if not held or not isinstance(law, SoftContactAcceleration):
            return Constraint(np.zeros((0, lay.n_x)), np.zeros(0))
        z = 3 * np.array(held) + 2  # the points' height rows
        jac = terms.contact_jacobian[z]
        room = np.array(
            [law.parameters[terms.closed[i]].margin_m - law.distance(terms, i) for i in held]
        )
        G = np.zeros((len(held), lay.n_x))
        G[:, lay.acc] = jac
        rate = room / HELD_APPROACH_S - jac @ terms.v
        return Constraint(G, rate / self._dt - terms.contact_drift[z])

    def solve(
        self, k: int, q: np.ndarray, v: np.ndarray, closed: tuple[int, ...], landing: bool = False
    ) -> _Step:
        """One step at sample ``k`` (ground tasks when ``closed``, else the flight's).

        ``landing``: the step is on the landing (`self.landing`'s references at ``k Δt``).
        """
        s = self.s
        terms = s.model.evaluate(q, v, closed)
        s.contact.set_target(closed, terms.contact_position)
        flight = not closed
        tasks = self._common_tasks(flight)
        touching = self._touching(terms) if landing else np.arange(0)
        if landing:
            self._landing_posture(k * self._dt)  # after _common_tasks set the stance
            tasks = self._landing_tasks(k * self._dt, terms, touching) + tasks
        elif not flight:
            tasks = self._ground_tasks(k, terms) + tasks
        rows, errors = [], {}
        for task in tasks:
            err = task.compute_error(terms)
            rows.append(CostRows(task.compute_jacobian(terms), err.commanded, task.cost))
            errors[task.name] = err.error
        hard = [s.eom.compute_equalities(terms)]
        if closed:
            hard.append(s.contact.compute_equalities(terms))
        eq = Equality.stack(hard, terms.layout.n_x)
        torque = s.torque.compute_qp_inequalities(terms)
        braking = s.braking.compute_qp_inequalities(terms)
        if flight:
            tiers = [
                torque,
                braking,
                s.flight_power.compute_qp_inequalities(terms),
                s.clearance.compute_qp_inequalities(terms),
                s.tilt.compute_qp_inequalities(terms),  # the last tier: the first to give way
            ]
        elif landing:  # every point closed until the end: no transition, nothing held down
            landed = (
                s.friction.compute_qp_inequalities(terms),
                s.cop.compute_qp_inequalities(terms, 1.0, touching),
            )
            # no tilt row: the landing's own tasks bring the trunk upright over the feet (a
            # landing held at the tilt bound completed plans whose landing fails without it)
            tiers = [_stacked(landed), torque, braking]
        else:
            t_k = k * self._dt
            share = 1.0
            for p in self.transition.unloading(terms, t_k):
                self.transition.start(p, self._last_fz.get(p, 0.0))
                share = min(share, self.transition.remaining(p, t_k))
            contact = (
                s.friction.compute_qp_inequalities(terms),
                s.cop.compute_qp_inequalities(terms, share),
                self.transition.compute_qp_inequalities(terms, t_k),
                self._held_down(terms, t_k),
            )
            tiers = [_stacked(contact), torque, braking, s.tilt.compute_qp_inequalities(terms)]
        reg = self._regularisation.get(len(closed))
        if reg is None:
            reg = self._regularisation[len(closed)] = s.regularisation(len(closed))
        sol = self._qp.solve(rows, eq, tiers, reg)
        fz = terms.layout.forces.start + 2
        self._last_fz = {p: float(sol.x[fz + 3 * i]) for i, p in enumerate(closed)}
        # the torque and braking rows: the first two tiers in flight, after the contacts else
        first = 0 if flight else len(tiers[0].h)
        limits = sol.slack[first : first + len(torque.h) + len(braking.h)]
        active = bool(len(limits)) and bool(limits.min() <= ACTIVE_TOL)
        nan = float("nan")
        com_error = errors.get("com")
        return _Step(
            terms=terms,
            x=sol.x,
            torques=terms.torques(sol.x),
            tiers=sol.tiers_kept,
            residual=sol.equality_residual,
            active=active,
            com_error=np.full(2, nan) if com_error is None else com_error,
            L_error=float(errors["angular_momentum"][0]) if "angular_momentum" in errors else nan,
            arm_error=_largest(errors.get("arm", self._arm_joint_error(terms, flight))),
            foot_error=_largest(errors.get("foot_pitch")) if not flight else nan,
        )


def _stacked(rows: tuple[Constraint, ...]) -> Constraint:
    """The rows of ``rows`` as one constraint (`Constraint.stack`, without its ``vstack``)."""
    return Constraint(np.concatenate([c.G for c in rows]), np.concatenate([c.h for c in rows]))


def _largest(err: np.ndarray | None) -> float:
    return float(np.abs(err).max()) if err is not None and len(err) else float("nan")


def _ground_peaks(setup: DynamicSetup, rec: _Recorder) -> np.ndarray:
    """Per joint, the ground phase's peak |τ q̇| (the larger of it and its mirror) [W]."""
    tau, v = np.array(rec.torques[:-1]), np.array(rec.v[:-1])[:, BASE_NV:]
    peak: np.ndarray = np.max(np.abs(tau * v), axis=0) * FLIGHT_POWER_SHARE
    for a, b in setup.mirror_pairs:
        peak[a] = peak[b] = max(peak[a], peak[b])
    return peak


def _set_flight_targets(setup: DynamicSetup, rec: _Recorder, lands: bool = False) -> None:
    """The flight's power caps and foot clearance, from the ground steps recorded so far.

    ``lands``: a landing is planned (the clearance down to the stance's heights).
    """
    setup.flight_power.set_target(_ground_peaks(setup, rec))
    setup.clearance.set_target(rec.q[-1], setup.q0 if lands else None)


@dataclass
class _Recorder:
    """The per-step rows of a `DynamicRun`, appended as the loop goes."""

    q: list[np.ndarray] = field(default_factory=list)
    v: list[np.ndarray] = field(default_factory=list)
    a: list[np.ndarray] = field(default_factory=list)
    forces: list[np.ndarray] = field(default_factory=list)
    torques: list[np.ndarray] = field(default_factory=list)
    com: list[np.ndarray] = field(default_factory=list)
    com_error: list[np.ndarray] = field(default_factory=list)
    L_y: list[float] = field(default_factory=list)
    L_y_error: list[float] = field(default_factory=list)
    arm_error: list[float] = field(default_factory=list)
    foot_error: list[float] = field(default_factory=list)
    closed: list[np.ndarray] = field(default_factory=list)
    contact_drift: list[float] = field(default_factory=list)
    limit_active: list[bool] = field(default_factory=list)
    tiers_kept: list[int] = field(default_factory=list)
    equality_residual: list[float] = field(default_factory=list)
    anchors: dict[int, np.ndarray] = field(default_factory=dict)
    #: The closed points of the last step (None before the first) and their anchors as
    #: rows, (n_c, 3).
    _anchored: tuple[int, ...] | None = None
    _anchor_rows: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    #: Which points are closed, and the flat indices of their forces in a (n_points, 3) row.
    _mask: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=bool))
    _force_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))

    def add(self, q: np.ndarray, v: np.ndarray, step: _Step, n_points: int) -> None:
        """Record one solved step at ``(q, v)``."""
        terms = step.terms
        closed = terms.closed
        if closed != self._anchored:  # newly closed points anchor where they are
            self.anchors = {
                p: self.anchors.get(p, terms.contact_position[i].copy())
                for i, p in enumerate(closed)
            }
            self._anchored = closed
            self._anchor_rows = np.array([self.anchors[p] for p in closed]).reshape(-1, 3)
            self._mask = np.zeros(n_points, dtype=bool)  # shared by the rows of this set
            self._mask[list(closed)] = True
            self._force_index = (3 * np.array(closed, dtype=int)[:, None] + np.arange(3)).ravel()
        forces = np.zeros((n_points, 3))
        forces.put(self._force_index, step.x[terms.layout.forces])
        mask = self._mask
        offset = terms.contact_position - self._anchor_rows
        drift = float(np.sqrt(np.max(np.sum(offset * offset, axis=1), initial=0.0)))
        self.q.append(q.copy())
        self.v.append(v.copy())
        self.a.append(step.x[terms.layout.acc].copy())
        self.forces.append(forces)
        self.torques.append(step.torques)
        self.com.append(terms.com)
        self.com_error.append(step.com_error)
        self.L_y.append(terms.L_y)
        self.L_y_error.append(step.L_error)
        self.arm_error.append(step.arm_error)
        self.foot_error.append(step.foot_error)
        self.closed.append(mask)
        self.contact_drift.append(drift)
        self.limit_active.append(step.active)
        self.tiers_kept.append(step.tiers)
        self.equality_residual.append(step.residual)

    def run(
        self,
        dt: float,
        takeoff_index: int,
        touchdown_index: int = -1,
        landing: LandingReference | None = None,
        touchdown_planned_s: float = float("nan"),
        touchdown_left_out_s: float = float("nan"),
    ) -> DynamicRun:
        """The recorded rows as a `DynamicRun`."""
        return DynamicRun(
            t=np.arange(len(self.q)) * dt,
            q=np.array(self.q),
            v=np.array(self.v),
            a=np.array(self.a),
            forces=np.array(self.forces),
            torques=np.array(self.torques),
            com=np.array(self.com),
            com_error=np.array(self.com_error),
            L_y=np.array(self.L_y),
            L_y_error=np.array(self.L_y_error),
            arm_error=np.array(self.arm_error),
            foot_error=np.array(self.foot_error),
            closed=np.array(self.closed),
            contact_drift=np.array(self.contact_drift),
            limit_active=np.array(self.limit_active),
            tiers_kept=np.array(self.tiers_kept),
            equality_residual=np.array(self.equality_residual),
            takeoff_index=takeoff_index,
            touchdown_index=touchdown_index,
            landing=landing,
            touchdown_planned_s=touchdown_planned_s,
            touchdown_left_out_s=touchdown_left_out_s,
        )


def _landing_step(
    stepper: DynamicStepper,
    k: int,
    q: np.ndarray,
    v: np.ndarray,
    closed: tuple[int, ...],
    dt: float,
) -> _Step:
    """One landing step; an infeasible one is a `LandingInfeasibleError` at its time."""
    try:
        return stepper.solve(k, q, v, closed, landing=True)
    except WholeBodyError as err:
        raise LandingInfeasibleError(f"landing at t = {k * dt:.3f} s: {err}", k * dt) from err


def integrate(
    setup: DynamicSetup,
    refs: DynamicReferences,
    plan: PhasePlan,
    cfg: JumpgenConfig,
    radius_m: float = 0.0,
    until_touchdown: bool = False,
) -> DynamicRun:
    """Integrate the dynamic resolution from the stance through take-off and the flight.

    The ground steps are those before the planned take-off (the last reference sample) while
    the contacts push: after the lowest point, a step whose vertical forces sum to at most
    ``dynamic.takeoff_force_n``, or where a toe carries at most that while the other pushes
    (`DynamicStepper.foot_off`), or whose limits cannot all hold with the contacts closed (a
    tier made soft: the legs at their full reach, a joint at its range that no floor force
    can stop), is the take-off, solved again without contacts. The flight lasts
    ``wholebody.flight_duration_s`` after the take-off, its power caps and foot clearance set
    from the ground steps; with ``landing.planned`` (and the soft contact law: a rigid point
    closing at the touchdown speed would need an impulse) it lasts to the touchdown instead (the
    feet braking toward flat, `jumpgen.wholebody.dynamic.landing`), and the landing runs with
    every contact point closed to the end of its standing. ``radius_m``: the contact spheres'
    radius [m] (the touchdown is where a sphere's lowest point reaches the floor).
    ``until_touchdown``: with a landing planned, stop before the touchdown step (a
    calibration's probe: the steps before it are the full plan's, each step depending only
    on the steps before it).
    """
    dt = 1.0 / cfg.wholebody.rate_hz
    n_flight = max(1, round(cfg.wholebody.flight_duration_s * cfg.wholebody.rate_hz))
    stepper = DynamicStepper(setup, refs, plan, cfg.dynamic.contact_transition_s)
    model = setup.model.model
    n_points, n_ground = len(setup.point_names), len(refs.t)
    soft = isinstance(setup.contact, SoftContactAcceleration)
    if cfg.landing.planned and not soft:
        logger.info("landing: planned with the soft contact law only; the plan ends in flight")
    rule = touchdown_rule(setup, radius_m) if cfg.landing.planned and soft else None
    stepper.lands = rule is not None
    every_point = tuple(range(n_points))
    q, v = setup.q0.copy(), np.zeros(model.nv)
    rec = _Recorder()
    takeoff, touchdown, k = -1, -1, 0
    planned_td = left_out = float("nan")
    while True:
        if touchdown >= 0:  # on the landing, to the end of its standing
            assert stepper.landing is not None
            step = _landing_step(stepper, k, q, v, every_point, dt)
            rec.add(q, v, step, n_points)
            if k * dt >= stepper.landing.t_end_s:
                break
            v = v + step.x[: model.nv] * dt
            q = pin.integrate(model, q, v * dt)
            k += 1
            continue
        closed = () if takeoff >= 0 or k >= n_ground - 1 else stepper.closed_at(k)
        if takeoff < 0 and not closed:  # the planned take-off, the contacts still pushing
            takeoff = k
            _set_flight_targets(setup, rec, stepper.lands)
        step = stepper.solve(k, q, v, closed)
        if rule is not None and takeoff >= 0 and not closed and rule.touched(step.terms):
            if until_touchdown:  # the plan ends in flight, before the touchdown
                left_out = k * dt
                break
            touchdown = k  # every point closes: the landing's references from this state
            stepper.landing = landing_reference(rule, step.terms, k * dt, setup, cfg)
            stepper.posture_ramp_s = cfg.landing.stance_ramp_s
            step = _landing_step(stepper, k, q, v, every_point, dt)
        if closed and k * dt >= plan.t_lowest:
            point_fz = step.x[step.terms.layout.forces][2::3]
            f_z = float(np.sum(point_fz))
            held = step.tiers >= TIERS_GROUND  # the tilt giving way alone is no take-off
            one_foot = stepper.foot_off(closed, point_fz, cfg.dynamic.takeoff_force_n)
            if f_z <= cfg.dynamic.takeoff_force_n or not held or one_foot:  # take off here
                takeoff = k
                _set_flight_targets(setup, rec, stepper.lands)
                step = stepper.solve(k, q, v, ())
        if takeoff == k and rule is not None:  # the phase plan's touchdown, ballistic
            planned_td = planned_touchdown_s(rule, k * dt, step.terms.com, step.terms.com_velocity)
        rec.add(q, v, step, n_points)
        if rule is None and takeoff >= 0 and k - takeoff + 1 >= n_flight:
            break
        if (
            rule is not None
            and takeoff >= 0
            and touchdown < 0
            and (k - takeoff) * dt > MAX_FLIGHT_S
        ):
            raise WholeBodyError(
                f"dynamic resolution: no touchdown within {MAX_FLIGHT_S} s of the take-off"
            )
        v = v + step.x[: model.nv] * dt
        q = pin.integrate(model, q, v * dt)
        k += 1
    if takeoff < 1:
        raise WholeBodyError("dynamic resolution: no ground step before the take-off")
    return rec.run(dt, takeoff, touchdown, stepper.landing, planned_td, left_out)
