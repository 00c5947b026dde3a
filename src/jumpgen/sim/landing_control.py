"""The landing in closed loop: the dynamic resolution's QP as a whole-body controller.

From the measured touchdown on, every control period (the servo rate, ``wholebody.rate_hz``)
the controller reads the MuJoCo state as a Pinocchio state (`jumpgen.sim.measured_state`)
and the foot points touching the floor, and solves the dynamic resolution's step
(`jumpgen.wholebody.dynamic`: the floating-base equation of motion and the closed points'
contact law as equalities, the friction pyramids and the centre of pressure, the torque
limits and the joint braking as the same tiers, DAQP) with the landing's tasks:

- the COM (x, z) follows a critically damped spring-damper (`ComLanding`) from its measured
  touchdown position and velocity to rest over the feet at the stance height,
- the centroidal angular momentum L_y → 0,
- every joint → the stance (`SimParams.landing_posture_weight`), left = right, the base's
  lateral motion and the non-pitch joints held (the resolution's own tasks),
- the torque effort.

Its torques go to the actuators (`LandingController.controls`): as feed-forward through the
position servos, which track the state integrated from the measured one with the QP's
acceleration over the period (``servo``), or alone (``torque``, the servos' gains off).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from jumpgen.config.params import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.robot.freejoint import quat_xyzw_to_matrix
from jumpgen.robot.model import BASE_NQ, BASE_NV
from jumpgen.sim.com_landing import ComLanding
from jumpgen.sim.measured_state import PinocchioState
from jumpgen.sim.planned_landing import PlannedLanding, RetimedLanding
from jumpgen.sim.setup import SimModel
from jumpgen.wholebody.dynamic.constraints import CentreOfPressure, Equality
from jumpgen.wholebody.dynamic.qp import CostRows, StepQP
from jumpgen.wholebody.dynamic.setup import DynamicSetup, build_setup
from jumpgen.wholebody.dynamic.tasks import (
    AccelerationTask,
    FootPlacementTask,
    JointTask,
    MomentumRateTask,
    TrunkPitchTask,
)
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

logger = logging.getLogger(__name__)
FloatArray = npt.NDArray[np.float64]
_XZ = [0, 2]


@dataclass(frozen=True)
class LandingStep:
    """One control period's solution.

    Attributes:
        acc: The QP's accelerations q̈ (Pinocchio ``v`` layout), (nv,).
        torques_nm: Joint torques, Pinocchio joint order [N·m], (n_joints,).
        tiers_kept: How many inequality tiers held (3: contacts, torque, braking).
        com_error_m: COM (x, z) minus its reference [m], (2,).
    """

    acc: FloatArray
    torques_nm: FloatArray
    tiers_kept: int
    com_error_m: FloatArray


class LandingController:
    """The whole-body landing controller of one run.

    Args:
        robot: The robot (its Pinocchio model: the controller's model).
        cfg: The configuration (``dynamic`` for the QP's limits and task gains, ``sim`` for
            the landing's).
        sm: The simulation model (actuator order, servo gains, contact spheres).
        planned: The plan's landing (None: the references are built from the measured
            touchdown alone); its COM, L_y and posture become the landing's references,
            started at the measured touchdown and corrected to its state (`RetimedLanding`).
    """

    def __init__(
        self,
        robot: Robot,
        cfg: JumpgenConfig,
        sm: SimModel,
        planned: PlannedLanding | None = None,
    ) -> None:
        self._robot, self._cfg, self._sm = robot, cfg, sm
        self._planned = planned
        self.retimed: RetimedLanding | None = None
        self.setup: DynamicSetup = build_setup(robot, cfg, robot.contact_friction)
        s, p = self.setup, cfg.sim
        q_idx = BASE_NQ + np.arange(robot.dof)
        v_idx = BASE_NV + np.arange(robot.dof)
        self._posture = JointTask(
            "landing_posture",
            q_idx,
            v_idx,
            p.landing_posture_weight,
            p.landing_posture_frequency_rad_s,
        )
        self._flight_posture = JointTask(
            "landing_flight",
            q_idx,
            v_idx,
            p.landing_posture_weight,
            cfg.dynamic.flight_frequency_rad_s,
        )
        self._momentum = MomentumRateTask(p.landing_momentum_weight, cfg.dynamic.momentum_gain_1_s)
        self._stance = self._posture.stance_target(s.q0)
        self._cop = CentreOfPressure(p.landing_cop_margin_m)
        #: The hip pitch joints' rows in the posture target, and the stance's base pitch.
        self._hips = np.array([robot.joint_index(n) for n in robot.role_joint_names["hip"]])
        self._stance_pitch = base_pitch(s.q0)
        self._held = [t for t in (s.hold,) if t is not None]
        self._qp = StepQP()
        self._period_s = 1.0 / cfg.wholebody.rate_hz
        #: The servo gains of the period's controls: the flight's (the run's) until the
        #: touchdown, ``sim.landing_kp_nm_per_rad`` / ``landing_kv_nms_per_rad`` from it.
        self._kp, self._kv = sm.kp, sm.kv
        self._act_joint = np.array([robot.joint_index(n) for n in sm.joint_names])
        self.reference: ComLanding | None = None
        stance_terms = s.model.evaluate(s.q0, np.zeros(robot.pin_model.nv), ())
        points = robot.contact_points_world(s.q0)
        #: The stance COM (x) relative to the feet points' mean, and its height [m].
        self._stance_offset_x = float(stance_terms.com[0] - points[:, 0].mean())
        self._stance_com_z = float(stance_terms.com[2])
        model = robot.pin_model
        base = next(
            i
            for i, f in enumerate(model.frames)
            if f.parentJoint == 1 and f.type == pin.FrameType.JOINT
        )
        pdata = model.createData()
        pin.framesForwardKinematics(model, pdata, s.q0)
        self._base = TrunkPitchTask(
            base,
            np.array(pdata.oMf[base].rotation),
            max(p.landing_base_weight, 1e-12),
            p.landing_posture_frequency_rad_s,
        )
        sides = [robot.foot.side_mask(side) for side in ("left", "right")]
        self._placement = FootPlacementTask(
            tuple(
                tuple(f for f, on in zip(robot.point_frame_ids, mask, strict=True) if on)
                for mask in sides
            ),
            np.array([points[mask, 0].mean() - stance_terms.com[0] for mask in sides]),
            max(p.landing_placement_weight, 1e-12),
            p.landing_placement_frequency_rad_s,
            axes=(0,),
        )

    @property
    def period_s(self) -> float:
        """The control period [s]."""
        return self._period_s

    def start(self, t_s: float, state: PinocchioState) -> ComLanding:
        """Take the landing's COM reference from the measured touchdown state."""
        terms = self.setup.model.evaluate(state.q, state.v, ())
        points = self._robot.contact_points_world(state.q)
        target = np.array([float(points[:, 0].mean()) + self._stance_offset_x, self._stance_com_z])
        self.reference = ComLanding(
            t0_s=t_s,
            pos0_m=np.array(terms.com[_XZ]),
            vel0_mps=np.array(terms.com_velocity[_XZ]),
            target_m=target,
            omega_rad_s=self._cfg.sim.landing_frequency_rad_s,
        )
        if self._planned is not None:
            self.retimed = RetimedLanding.at_touchdown(
                self._planned,
                t_s,
                self.reference.pos0_m,
                self.reference.vel0_mps,
                target,
                self._cfg.sim.landing_frequency_rad_s,
            )
        logger.debug(
            "landing from t = %.4f s: COM (x, z) %s at %s m/s, to %s",
            t_s,
            self.reference.pos0_m,
            self.reference.vel0_mps,
            target,
        )
        return self.reference

    def _flight_tasks(self, state: PinocchioState) -> list[AccelerationTask]:
        """From the apex to the touchdown: the joints to the stance, the soles flat.

        With ``sim.landing_leg_compensation`` the hips' targets are the stance's less the
        base's pitch from the stance's: the thighs keep their stance orientation in the world.
        """
        s = self.setup
        pos, vel, acc = self._stance
        if self._cfg.sim.landing_leg_compensation:
            pos = pos.copy()
            pos[self._hips] -= base_pitch(state.q) - self._stance_pitch
        self._flight_posture.set_target(pos, vel, acc)
        s.foot.set_target(0.0, 0.0, 0.0)
        tasks: list[AccelerationTask] = [self._flight_posture, s.foot, s.lateral, s.symmetry]
        if self._cfg.sim.landing_placement_weight > 0.0:
            tasks.append(self._placement)
        tasks.append(s.effort)
        for held in self._held:
            held.set_target(*held.stance_target(s.q0))
            tasks.append(held)
        return tasks

    def _tasks(self, t_s: float, state: PinocchioState) -> list[AccelerationTask]:
        s, ref = self.setup, self.reference
        if ref is None:
            return self._flight_tasks(state)
        if self.retimed is None:
            s.com.set_target(*ref.at(t_s))
            self._momentum.set_target(0.0, 0.0)
            self._posture.set_target(*self._stance)
        else:
            s.com.set_target(*self.retimed.com(t_s))
            self._momentum.set_target(*self.retimed.momentum(t_s))
            self._posture.set_target(*self.retimed.posture(t_s))
        s.foot.set_target(0.0, 0.0, 0.0)  # the soles flat, as at the stance
        tasks: list[AccelerationTask] = [s.com, self._momentum, self._posture, s.foot]
        if self._cfg.sim.landing_base_weight > 0.0:
            tasks.append(self._base)
        tasks += [s.lateral, s.symmetry, s.effort]
        for held in self._held:
            held.set_target(*held.stance_target(s.q0))
            tasks.append(held)
        return tasks

    def solve(self, t_s: float, state: PinocchioState, closed: tuple[int, ...]) -> LandingStep:
        """One control period at the measured ``state`` with the points ``closed`` touching.

        Before `start` (in flight, from the apex) the flight's tasks: the joints to the
        stance and the soles flat, within the torque and braking limits.
        """
        s = self.setup
        terms: StepTerms = s.model.evaluate(state.q, state.v, closed)
        s.contact.set_target(closed, terms.contact_position)
        rows, com_error = [], np.zeros(2)
        for task in self._tasks(t_s, state):
            err = task.compute_error(terms)
            rows.append(CostRows(task.compute_jacobian(terms), err.commanded, task.cost))
            if task is s.com:
                com_error = err.error
        hard = [s.eom.compute_equalities(terms)]
        if closed:
            hard.append(s.contact.compute_equalities(terms))
        eq = Equality.stack(hard, terms.layout.n_x)
        contact = (
            (
                s.friction.compute_qp_inequalities(terms),
                self._cop.compute_qp_inequalities(terms),
            )
            if closed
            else ()
        )
        tiers = [
            _stacked(contact, terms.layout.n_x),
            s.torque.compute_qp_inequalities(terms),
            s.braking.compute_qp_inequalities(terms),
        ]
        sol = self._qp.solve(rows, eq, tiers, s.regularisation(len(closed)))
        return LandingStep(
            acc=np.array(sol.x[terms.layout.acc]),
            torques_nm=np.asarray(terms.torques(sol.x)),
            tiers_kept=sol.tiers_kept,
            com_error_m=np.asarray(com_error, dtype=float),
        )

    def use_landing_gains(self) -> None:
        """From the touchdown: the servos' gains of the landing (`set_servo_gains`)."""
        p = self._cfg.sim
        self._kp, self._kv = set_servo_gains(
            self._sm, p.landing_kp_nm_per_rad, p.landing_kv_nms_per_rad
        )

    def controls(self, state: PinocchioState, step: LandingStep, n_sub: int) -> FloatArray:
        """The actuator controls of the ``n_sub`` physics steps of one period, (n_sub, nu).

        ``kp ctrl = kp q_ref + kv v_ref + τ`` with ``q_ref = q + q̇ τ + ½ q̈ τ²``,
        ``v_ref = q̇ + q̈ τ`` at each step's time ``τ`` into the period: the servo's
        ``kp (ctrl − q) − kv q̇`` is the QP's torque plus a PD on the state's departure from
        the QP's acceleration within the period; with ``kp = 0`` (`set_servo_gains`) the
        actuators are motors and ``ctrl = τ``.
        """
        sm, j = self._sm, self._act_joint
        tau = step.torques_nm[j]
        if not np.any(self._kp):
            return np.asarray(np.broadcast_to(tau, (n_sub, len(j))).copy())
        q = state.q[BASE_NQ + j]
        v = state.v[BASE_NV + j]
        a = step.acc[BASE_NV + j]
        times = (np.arange(n_sub) * sm.timestep_s)[:, None]
        v_ref = v + a * times
        q_ref = q + v * times + 0.5 * a * times**2
        return np.asarray(q_ref + (self._kv * v_ref + tau) / self._kp)


def set_servo_gains(sm: SimModel, kp: float, kv: float) -> tuple[FloatArray, FloatArray]:
    """Give every actuator the servo ``kp (ctrl − q) − kv q̇``; with ``kp = 0`` a motor.

    The motor (``kp = 0``) is ``force = ctrl`` [N·m] (its force range still bounds it); the
    damping stays implicit in MuJoCo's step either way.

    Returns:
        The gains per actuator (kp, kv) as the controls use them (0, 0 for a motor).
    """
    m, nu = sm.model, sm.model.nu
    if kp <= 0.0:
        m.actuator_gainprm[:, 0] = 1.0
        m.actuator_biasprm[:, :3] = 0.0
        return np.zeros(nu), np.zeros(nu)
    m.actuator_gainprm[:, 0] = kp
    m.actuator_biasprm[:, 1] = -kp
    m.actuator_biasprm[:, 2] = -kv
    return np.full(nu, kp), np.full(nu, kv)


def base_pitch(q: np.ndarray) -> float:
    """The base's pitch about world y of a Pinocchio configuration [rad]."""
    R = quat_xyzw_to_matrix(q[3:7])
    return float(math.atan2(R[0, 2], R[2, 2]))


def loaded_points(sm: SimModel, data: mujoco.MjData, threshold_n: float) -> tuple[int, ...]:
    """The foot points (foot model order) whose sphere the floor pushes on by > ``threshold_n``.

    Read from the contacts and their forces (``mj_contactForce``) as the last ``mj_step``
    left them, i.e. the previous physics step's: call it before ``mj_step1`` (which rebuilds
    the contacts without their forces). The monitor's contact rule reads the same forces.
    """
    loads = np.zeros(len(sm.sphere_site_ids))
    contact, force = data.contact, np.zeros(6)
    for c in range(data.ncon):
        g1, g2 = int(contact.geom[c, 0]), int(contact.geom[c, 1])
        for sphere, other in ((g1, g2), (g2, g1)):
            k = int(sm.sphere_of_geom[sphere])
            if k >= 0 and sm.is_ground_geom[other]:
                mujoco.mj_contactForce(sm.model, data, c, force)
                loads[k] += abs(force[0])
    return tuple(int(k) for k in np.flatnonzero(loads > threshold_n))


def _stacked(rows: tuple[Constraint, ...], n_x: int) -> Constraint:
    if not rows:
        return Constraint(np.zeros((0, n_x)), np.zeros(0))
    return Constraint(np.concatenate([c.G for c in rows]), np.concatenate([c.h for c in rows]))
