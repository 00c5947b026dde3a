"""Inverse dynamics of a planned motion: the contact forces that realise it, and joint torques.

At every sample of the ground phase the planned motion asks for a centroidal wrench: the rate
of change of the centroidal momentum plus gravity,

    Σ f_i = ḣ_lin + m g e_z,        Σ (p_i − c) × f_i = ḣ_ang          (about the COM c)

(Pinocchio's `computeCentroidalMomentumTimeVariation`). The floor can only push, within
friction: each loaded contact point ``p_i`` (every contact sphere of the foot model, both feet;
a point that the plan has raised carries nothing) gets a force in the linearised friction pyramid,
``f_i = Σ_k λ_ik g_k`` with ``λ ≥ 0`` and the four edges ``g_k = (±μ, 0, 1), (0, ±μ, 1)``.
The split is the non-negative least-squares solution of the wrench equations, with a small
Tikhonov term that shares the load (`FORCE_REGULARISATION`). What the floor cannot provide
(a pull, a centre of pressure outside the loaded points, a slide) is left as the wrench error,
and the plan is infeasible there.

The joint torques are then ``τ = RNEA(q, v, a)_joints − Σ J_iᵀ f_i`` (Pinocchio), and checked
against the model's torque limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import pinocchio as pin
from scipy.optimize import nnls

from jumpgen.planning.phase_plan import PhasePlan
from jumpgen.robot import Robot
from jumpgen.vocabulary import GRAVITY_M_S2

FloatArray = npt.NDArray[np.float64]
FORCE_REGULARISATION = 1e-6
"""Weight of ``‖λ‖²`` against the wrench error [(N or N·m)²/N²]: shares the load between the
points without measurably changing a feasible wrench (its error stays below 1e-3 N)."""


@dataclass(frozen=True)
class ContactPoint:
    """One point contact: a foot contact sphere's lowest point on the floor.

    Attributes:
        name: The site name (e.g. ``l_toe``; the foot model's `FootContact.site`).
        frame_id: Pinocchio frame id of the sphere centre.
        friction: Coulomb friction coefficient with the floor.
    """

    name: str
    frame_id: int
    friction: float


@dataclass(frozen=True)
class PlannedDynamics:
    """Contact forces and joint torques of a planned motion, sample by sample.

    Attributes:
        t: Time [s], (n,).
        point_names: The contact points' site names, in the foot model's order (the default
            robot: l_toe, r_toe, l_heel, r_heel).
        loaded: (n, n_points) whether each contact point may carry load (that order).
        contact_points_world_m: (n, n_points, 3) where each point touches the floor, world [m].
        contact_forces_world_n: (n, n_points, 3) force of the floor on each point, world [N].
        required_wrench: (n, 6) the centroidal wrench the motion asks for: force x, y, z [N],
            moment about the COM x, y, z [N·m].
        wrench_error: (n, 6) required minus realised wrench (0 where the floor can provide it).
        cop_x_m: (n,) x of the centre of pressure the motion asks for on the floor [m]
            (NaN without vertical force).
        joint_torques_nm: (n, n_joints) joint torques [N·m], MJCF joint order.
        base_residual: (n, 6) what the base would need besides the contact forces (the free
            flyer's rows of ``RNEA − Σ Jᵀ f``, base frame): zero where the wrench is met.
        raised_points: (n_points,) whether the tiptoe raises each point (the foot model's
            points that do not stay on the tiptoe: the heels of the default robot).
        friction: (n_points,) each point's Coulomb friction coefficient with the floor [-].
        forces_from_plan: Whether ``contact_forces_world_n`` are the plan's own forces (the
            dynamic resolution's) rather than this module's split of the wrench.
    """

    t: FloatArray
    point_names: tuple[str, ...]
    loaded: npt.NDArray[np.bool_]
    contact_points_world_m: FloatArray
    contact_forces_world_n: FloatArray
    required_wrench: FloatArray
    wrench_error: FloatArray
    cop_x_m: FloatArray
    joint_torques_nm: FloatArray
    base_residual: FloatArray
    raised_points: npt.NDArray[np.bool_]
    friction: FloatArray
    forces_from_plan: bool


def contact_points(robot: Robot) -> tuple[ContactPoint, ...]:
    """The foot model's contact points (its order) with their floor friction.

    The friction of a sphere on the floor is the larger of the two geoms' (MuJoCo's default).
    """
    return tuple(
        ContactPoint(s.site, frame, float(mu))
        for s, frame, mu in zip(
            robot.foot.points, robot.point_frame_ids, robot.contact_friction, strict=True
        )
    )


def contact_schedule(
    robot: Robot, q: FloatArray, closed: npt.NDArray[np.bool_], tolerance_m: float
) -> npt.NDArray[np.bool_]:
    """Which contact points may carry load at each sample: closed by the plan and on the floor.

    A point may carry load only where the phase plan closes it (its segment's contacts: all
    points on the flat foot, the foot model's tiptoe points on the tiptoe, none in flight) and
    it is on the floor (within `tolerance_m` of its standing height). A heel that the tiptoe
    raises from rest is open from the tiptoe start although still near the floor, and a point
    that a plan lifts inside a closed segment (the kinematic foot rule's ankle-limit branch)
    carries nothing once it is above the tolerance.

    Args:
        robot: The robot.
        q: (n, nq) configurations.
        closed: (n, n_points) whether the phase plan closes each point, in `contact_points`
            order (`PhasePlan.contacts_at` of the foot model's point names; all False in
            flight).
        tolerance_m: A point counts as down below its standing height plus this [m].

    Returns:
        (n, n_points) in `contact_points` order.
    """
    model = robot.pin_model
    data = model.createData()
    frames = [p.frame_id for p in contact_points(robot)]
    heights = np.empty((len(q), len(frames)))
    for k, qk in enumerate(q):
        pin.framesForwardKinematics(model, data, qk)
        heights[k] = [data.oMf[f].translation[2] for f in frames]
    return np.asarray(closed & (heights <= heights[0] + tolerance_m))


def planned_contacts(
    robot: Robot, t: FloatArray, phases: npt.NDArray[np.object_], plan: PhasePlan
) -> npt.NDArray[np.bool_]:
    """(n, n_points) the points the phase plan closes at each sample (none off the ground).

    Args:
        robot: The robot (its foot model names the points).
        t: (n,) time [s].
        phases: (n,) the phase of each sample (`JointTrajectory.phase`).
        plan: The phase plan the trajectory was resolved with.
    """
    names = tuple(p.name for p in robot.foot.points)
    on_ground = plan.on_ground(phases)
    return np.asarray(on_ground[:, None] & plan.contacts_at(t, names))


def _generators(mu: float) -> FloatArray:
    """(3, 4) edges of the linearised friction pyramid of one point."""
    return np.array([[mu, -mu, 0.0, 0.0], [0.0, 0.0, mu, -mu], [1.0, 1.0, 1.0, 1.0]])


def _skew(r: FloatArray) -> FloatArray:
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def split_wrench(
    wrench: FloatArray,
    points_rel_com: FloatArray,
    friction: FloatArray,
    loaded: npt.NDArray[np.bool_],
) -> tuple[FloatArray, FloatArray]:
    """Contact forces within the friction pyramids that best realise a centroidal wrench.

    Args:
        wrench: (6,) required force [N] and moment about the COM [N·m].
        points_rel_com: (k, 3) contact points minus the COM, world frame [m].
        friction: (k,) friction coefficients.
        loaded: (k,) which points may carry load.

    Returns:
        ``(forces, error)``: (k, 3) forces [N] (zero at unloaded points) and the (6,) wrench
        error, required minus realised.
    """
    k = len(points_rel_com)
    forces = np.zeros((k, 3))
    idx = np.flatnonzero(loaded)
    if idx.size == 0:
        return forces, wrench.copy()
    blocks = []
    for i in idx:
        g = _generators(float(friction[i]))
        blocks.append(np.vstack((g, _skew(points_rel_com[i]) @ g)))
    A = np.hstack(blocks)
    n_lambda = A.shape[1]
    A_reg = np.vstack((A, np.sqrt(FORCE_REGULARISATION) * np.eye(n_lambda)))
    b_reg = np.concatenate((wrench, np.zeros(n_lambda)))
    lam, _ = nnls(A_reg, b_reg, maxiter=50 * n_lambda)
    for j, i in enumerate(idx):
        forces[i] = _generators(float(friction[i])) @ lam[4 * j : 4 * j + 4]
    return forces, wrench - A @ lam


def centre_of_pressure_x(com_world: FloatArray, wrench: FloatArray) -> float:
    """X of the point on the floor (z = 0) where the required wrench acts [m].

    From ``M_y = (p − c)_z F_x − (p − c)_x F_z`` with ``p_z = 0``.
    """
    fx, fz, my = wrench[0], wrench[2], wrench[4]
    if fz <= 1e-9:
        return float("nan")
    return float(com_world[0] - (my + com_world[2] * fx) / fz)


def _realised_wrench(forces: FloatArray, points_rel_com: FloatArray) -> FloatArray:
    """(6,) the force [N] and the moment about the COM [N·m] of point forces."""
    return np.concatenate((forces.sum(axis=0), np.cross(points_rel_com, forces).sum(axis=0)))


def plan_dynamics(
    robot: Robot,
    t: FloatArray,
    q: FloatArray,
    v: FloatArray,
    a: FloatArray,
    loaded: npt.NDArray[np.bool_],
    plan_forces_world_n: FloatArray | None = None,
) -> PlannedDynamics:
    """Contact forces and joint torques of a planned motion (Pinocchio conventions).

    Without ``plan_forces_world_n`` (the kinematic method, which plans no forces) the
    required wrench is split over the loaded points (`split_wrench`). With them (the dynamic
    resolution records its QP's forces) those forces are used as they are, at the loaded
    points: the wrench error is the required wrench minus theirs, and the torques follow from
    them, so the checks see the plan's own forces and torques (a plan's force at a point that
    is not loaded is left out, and shows as wrench error).

    Args:
        robot: The robot.
        t: (n,) time [s].
        q: (n, nq) configurations.
        v: (n, nv) velocities.
        a: (n, nv) accelerations.
        loaded: (n, n_points) which contact points may carry load (all False in flight).
        plan_forces_world_n: (n, n_points, 3) the plan's own force of the floor on each
            point at its sphere's lowest point, world axes [N], or None.

    Returns:
        The forces, the wrench the floor could not provide, and the joint torques.
    """
    model = robot.pin_model
    data = model.createData()
    points = contact_points(robot)
    mu = np.array([p.friction for p in points])
    n = len(t)
    forces = np.zeros((n, len(points), 3))
    where = np.zeros((n, len(points), 3))
    required = np.zeros((n, 6))
    error = np.zeros((n, 6))
    cop = np.full(n, np.nan)
    torques = np.zeros((n, model.nv - 6))
    base = np.zeros((n, 6))
    radius = robot.contact_radius_m
    gravity_n = np.array([0.0, 0.0, robot.mass_kg * GRAVITY_M_S2])
    for k in range(n):
        qk, vk, ak = q[k], v[k], a[k]
        dh = pin.computeCentroidalMomentumTimeVariation(model, data, qk, vk, ak)
        com = data.com[0].copy()
        wrench = np.concatenate((dh.linear + gravity_n, dh.angular))
        pin.updateFramePlacements(model, data)
        rel = np.array([data.oMf[p.frame_id].translation - com for p in points])
        rel[:, 2] -= radius  # the sphere's lowest point, on the floor
        if plan_forces_world_n is None:
            f, err = split_wrench(wrench, rel, mu, loaded[k])
        else:
            f = np.where(loaded[k][:, None], plan_forces_world_n[k], 0.0)
            err = wrench - _realised_wrench(f, rel)
        tau = pin.rnea(model, data, qk, vk, ak).copy()
        pin.computeJointJacobians(model, data, qk)
        for i, p in enumerate(points):
            if loaded[k, i]:
                # the force acts at the sphere's lowest point, `radius` below its centre frame
                J = pin.getFrameJacobian(model, data, p.frame_id, pin.LOCAL_WORLD_ALIGNED)
                # offset × f with offset = (0, 0, -r): (r f_y, -r f_x, 0)
                moment = (radius * f[i, 1], -radius * f[i, 0], 0.0)
                tau -= J.T @ np.concatenate((f[i], moment))
        forces[k], required[k], error[k], where[k] = f, wrench, err, rel + com
        cop[k] = centre_of_pressure_x(com, wrench) if loaded[k].any() else np.nan
        base[k], torques[k] = tau[:6], tau[6:]
    names = tuple(p.name for p in points)
    raised = ~robot.foot.stays_on_tiptoe
    return PlannedDynamics(
        t,
        names,
        loaded,
        where,
        forces,
        required,
        error,
        cop,
        torques,
        base,
        raised,
        mu,
        plan_forces_world_n is not None,
    )
