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


def realised_wrenches(forces: FloatArray, points_rel_com: FloatArray) -> FloatArray:
    """`_realised_wrench` of every sample at once: (n, 6) from (n, k, 3) forces and points."""
    return np.concatenate(
        (forces.sum(axis=1), np.cross(points_rel_com, forces).sum(axis=1)), axis=1
    )


def centre_of_pressure_xs(com_world: FloatArray, wrench: FloatArray) -> FloatArray:
    """`centre_of_pressure_x` of every sample: (n,) from (n, 3) COMs and (n, 6) wrenches [m]."""
    fx, fz, my = wrench[:, 0], wrench[:, 2], wrench[:, 4]
    out = np.full(len(fz), np.nan)
    up = fz > 1e-9
    out[up] = com_world[up, 0] - (my[up] + com_world[up, 2] * fx[up]) / fz[up]
    return out


@dataclass(frozen=True)
class _Samples:
    """What `plan_dynamics` reads from Pinocchio at every sample (the rest is batched).

    Attributes:
        dh: (n, 6) the centroidal momentum's rate (linear [N], angular about the COM [N·m]).
        com: (n, 3) the COM, world [m].
        centres: (n, k, 3) the contact spheres' centres, world [m].
        rnea: (n, nv) ``RNEA(q, v, a)`` (no contact force).
        loaded_k: (m,) the sample of each loaded (sample, point) pair, in sample order.
        loaded_i: (m,) its point.
        jacobians: (m, 6, nv) that point's sphere-centre Jacobian, world-aligned axes.
    """

    dh: FloatArray
    com: FloatArray
    centres: FloatArray
    rnea: FloatArray
    loaded_k: npt.NDArray[np.intp]
    loaded_i: npt.NDArray[np.intp]
    jacobians: FloatArray


def _pinocchio_samples(
    model: pin.Model,
    frames: tuple[int, ...],
    q: FloatArray,
    v: FloatArray,
    a: FloatArray,
    loaded: npt.NDArray[np.bool_],
) -> _Samples:
    """Pinocchio's terms of every sample (one loop: Pinocchio has no batched call)."""
    data = model.createData()
    n, k = len(q), len(frames)
    dh, com = np.empty((n, 6)), np.empty((n, 3))
    centres, rnea = np.empty((n, k, 3)), np.empty((n, model.nv))
    loaded_k, loaded_i = np.nonzero(loaded)
    jacobians = np.empty((len(loaded_k), 6, model.nv))
    lwa, j = pin.LOCAL_WORLD_ALIGNED, 0
    for s in range(n):
        qs, vs, as_ = q[s], v[s], a[s]
        dh[s] = pin.computeCentroidalMomentumTimeVariation(model, data, qs, vs, as_).vector
        com[s] = data.com[0]
        pin.updateFramePlacements(model, data)
        for i, f in enumerate(frames):
            centres[s, i] = data.oMf[f].translation
        rnea[s] = pin.rnea(model, data, qs, vs, as_)
        if loaded[s].any():
            pin.computeJointJacobians(model, data, qs)
            for p in np.flatnonzero(loaded[s]):
                jacobians[j] = pin.getFrameJacobian(model, data, frames[p], lwa)
                j += 1
    return _Samples(dh, com, centres, rnea, loaded_k, loaded_i, jacobians)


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

    Pinocchio's terms are read sample by sample (`_pinocchio_samples`); the wrenches, the
    forces' moments and torques and the centres of pressure are computed for all samples at
    once (the same formulas, element by element).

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
    points = contact_points(robot)
    mu = np.array([p.friction for p in points])
    loaded = np.asarray(loaded, dtype=bool)
    radius = robot.contact_radius_m
    gravity_n = np.array([0.0, 0.0, robot.mass_kg * GRAVITY_M_S2])
    pin_s = _pinocchio_samples(model, tuple(p.frame_id for p in points), q, v, a, loaded)
    com = pin_s.com
    required = pin_s.dh.copy()
    required[:, :3] += gravity_n
    rel = pin_s.centres - com[:, None, :]
    rel[:, :, 2] -= radius  # the sphere's lowest point, on the floor
    if plan_forces_world_n is None:
        forces, error = np.zeros(rel.shape), np.zeros(required.shape)
        for k in range(len(t)):
            forces[k], error[k] = split_wrench(required[k], rel[k], mu, loaded[k])
    else:
        forces = np.where(loaded[:, :, None], plan_forces_world_n, 0.0)
        error = required - realised_wrenches(forces, rel)
    # τ = RNEA − Σ Jᵀ (f, offset × f), the force at the sphere's lowest point, `radius` below
    # its centre frame: offset × f with offset = (0, 0, −r) is (r f_y, −r f_x, 0)
    f = forces[pin_s.loaded_k, pin_s.loaded_i]
    wrench = np.zeros((len(f), 6, 1))
    wrench[:, :3, 0] = f
    wrench[:, 3, 0], wrench[:, 4, 0] = radius * f[:, 1], -radius * f[:, 0]
    contribution = np.matmul(pin_s.jacobians.transpose(0, 2, 1), wrench)[:, :, 0]
    tau = pin_s.rnea.copy()
    for i in range(len(points)):  # the points in order, as the per-sample sum
        pick = pin_s.loaded_i == i
        tau[pin_s.loaded_k[pick]] -= contribution[pick]
    cop = np.where(loaded.any(axis=1), centre_of_pressure_xs(com, required), np.nan)
    where = rel + com[:, None, :]
    base, torques = tau[:, :6], tau[:, 6:]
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
