"""The Pinocchio quantities of one dynamic step, evaluated once and shared by tasks and limits.

The decision variables of the step are ``x = [q̈ (nv), f (3 per closed contact point)]``
(`DecisionLayout`). `DynamicModel.evaluate` computes, at ``(q, v)``, the mass matrix, the
nonlinear effects, the contact Jacobians and their drifts, the COM and centroidal rows and the
frame placements; `StepTerms` holds them for the tasks and constraints of that step. One pass
of Pinocchio's ``computeAllTerms`` gives all of them (tests/wholebody/dynamic checks them
against Pinocchio's separate algorithms: crba, rnea, the Jacobians, the centroidal dynamics).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pinocchio as pin

from jumpgen.robot import Robot
from jumpgen.robot.model import BASE_NV

#: Index of the angular y row in Pinocchio's 6-row centroidal momentum (linear, angular).
ANGULAR_Y = 4


@dataclass(frozen=True)
class DecisionLayout:
    """Where the unknowns of one step sit in ``x``.

    Attributes:
        nv: Size of Pinocchio's velocity (the accelerations come first).
        n_contacts: Number of closed contact points (3 force components each, world frame).
    """

    nv: int
    n_contacts: int

    @cached_property
    def n_x(self) -> int:
        """Number of unknowns."""
        return self.nv + 3 * self.n_contacts

    @cached_property
    def acc(self) -> slice:
        """The joint accelerations q̈ (Pinocchio's v order)."""
        return slice(0, self.nv)

    def force(self, i: int) -> slice:
        """The force (x, y, z) of the ``i``-th closed point [N]."""
        return slice(self.nv + 3 * i, self.nv + 3 * i + 3)

    @cached_property
    def forces(self) -> slice:
        """All contact forces."""
        return slice(self.nv, self.n_x)


@dataclass(slots=True)
class StepTerms:
    """The model at one ``(q, v)``.

    Read only by convention (not frozen: that costs an ``object.__setattr__`` per field at
    every step); its arrays are its own copies, not views of the Pinocchio data.

    Attributes:
        q: Configuration.
        v: Velocity.
        layout: The unknowns' layout (closed points only).
        closed: Indices into the robot's contact points (`Robot.point_frame_ids`) closed now.
        M: Mass matrix, (nv, nv).
        h: Nonlinear effects ``C v + g``, (nv,).
        contact_jacobian: Per closed point, the linear Jacobian of its sphere centre (the
            constrained point), world axes, (3 n_c, nv).
        contact_drift: Its classical acceleration at q̈ = 0, (3 n_c,).
        contact_position: The sphere centres, world [m], (n_c, 3).
        force_jacobian: Per closed point, the Jacobian of the sphere's lowest point, where the
            floor's force acts (``J_lin − [r]× J_ang``, r = (0, 0, −radius)), (3 n_c, nv).
        com: COM, world [m], (3,).
        com_velocity: Its velocity [m/s], (3,).
        com_jacobian: ``J_G``, (3, nv).
        com_drift: COM acceleration at q̈ = 0 [m/s²], (3,).
        momentum_row: Row of the centroidal momentum matrix for L_y (about the COM), (nv,).
        momentum_drift: ``(Ȧ_G v)_Ly`` [N·m].
        L_y: Centroidal angular momentum about +y [kg·m²/s].
        torque_map: ``T`` of the joint torques ``τ = T x + h_joints`` (the joint rows of the
            equation of motion), (nv − 6, n_x).
        model: The Pinocchio model.
        data: The Pinocchio data of this evaluation (frame placements, Jacobians; read only).
    """

    q: np.ndarray
    v: np.ndarray
    layout: DecisionLayout
    closed: tuple[int, ...]
    M: np.ndarray
    h: np.ndarray
    contact_jacobian: np.ndarray
    contact_drift: np.ndarray
    contact_position: np.ndarray
    force_jacobian: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    com_jacobian: np.ndarray
    com_drift: np.ndarray
    momentum_row: np.ndarray
    momentum_drift: float
    L_y: float
    torque_map: np.ndarray
    model: pin.Model
    data: pin.Data

    def frame_jacobian(self, frame_id: int) -> np.ndarray:
        """The 6-row Jacobian of a frame, world-aligned axes at the frame (linear, angular)."""
        return np.asarray(
            pin.getFrameJacobian(self.model, self.data, frame_id, pin.LOCAL_WORLD_ALIGNED)
        )

    def frame_drift(self, frame_id: int) -> np.ndarray:
        """The classical acceleration (linear, angular) of a frame at q̈ = 0, world axes."""
        acc = pin.getFrameClassicalAcceleration(
            self.model, self.data, frame_id, pin.LOCAL_WORLD_ALIGNED
        )
        return np.array(acc.vector)  # (linear, angular), copied while acc lives

    def frame_velocity(self, frame_id: int) -> np.ndarray:
        """The velocity (linear, angular) of a frame, world axes."""
        vel = pin.getFrameVelocity(self.model, self.data, frame_id, pin.LOCAL_WORLD_ALIGNED)
        return np.array(vel.vector)

    def frame_rotation(self, frame_id: int) -> np.ndarray:
        """The world rotation of a frame, (3, 3)."""
        return np.asarray(self.data.oMf[frame_id].rotation)

    def torques(self, x: np.ndarray) -> np.ndarray:
        """Joint torques ``S (M q̈ + h − Σ J_fᵀ f)`` of a solution ``x`` [N·m], (nv − 6,)."""
        return np.asarray(self.torque_map @ x + self.h[BASE_NV:])


class DynamicModel:
    """Evaluates `StepTerms` of one robot (its own Pinocchio data).

    Args:
        robot: The robot (its full Pinocchio model and contact points).
    """

    def __init__(self, robot: Robot) -> None:
        self.model = robot.pin_model
        self.data = self.model.createData()
        self.point_frames = tuple(robot.point_frame_ids)
        self._radius = robot.contact_radius_m
        # the strict lower triangle's flat indices and those of its mirror in the upper one
        lower = np.tril_indices(self.model.nv, -1)
        self._lower = np.ravel_multi_index(lower, (self.model.nv,) * 2)
        self._upper = np.ravel_multi_index(lower[::-1], (self.model.nv,) * 2)
        self._layouts: dict[int, DecisionLayout] = {}

    def _layout(self, n_contacts: int) -> DecisionLayout:
        layout = self._layouts.get(n_contacts)
        if layout is None:
            layout = self._layouts[n_contacts] = DecisionLayout(self.model.nv, n_contacts)
        return layout

    def evaluate(self, q: np.ndarray, v: np.ndarray, closed: tuple[int, ...]) -> StepTerms:
        """The terms at ``(q, v)`` with the contact points ``closed`` (indices) closed.

        One pass of ``pin.computeAllTerms`` gives the mass matrix, the nonlinear effects, the
        joint Jacobians, the COM with its Jacobian, the centroidal map ``A_G`` with its time
        variation ``Ȧ_G`` and the joints' accelerations at ``q̈ = 0`` (what the drifts read);
        the frames are then placed once (``updateFramePlacements``).
        """
        model, data, nv = self.model, self.data, self.model.nv
        pin.computeAllTerms(model, data, q, v)
        pin.updateFramePlacements(model, data)
        row, dAg = np.array(data.Ag[ANGULAR_Y]), data.dAg  # dAg: a view, read here only
        # computeAllTerms fills the upper triangle of its (column-major) M: the C-ordered copy
        # of its transpose holds it as the lower triangle, mirrored into the upper one
        M = np.array(data.M.T)
        np.put(M, self._upper, M.take(self._lower))
        frames = [self.point_frames[p] for p in closed]
        lwa = pin.LOCAL_WORLD_ALIGNED
        # each closed point's 6-row Jacobian, (n_c, 6, nv), and its classical acceleration
        J = np.array([pin.getFrameJacobian(model, data, f, lwa) for f in frames]).reshape(-1, 6, nv)
        acc = [pin.getFrameClassicalAcceleration(model, data, f, lwa) for f in frames]
        # the lowest point's rows J_c − [o]ₓ J_ω with o = (0, 0, −r): (x − r ω_y, y + r ω_x, z)
        Jf = J[:, :3].copy()
        Jf[:, 0] -= self._radius * J[:, 4]
        Jf[:, 1] += self._radius * J[:, 3]
        Jf = Jf.reshape(-1, nv)
        torque_map = np.empty((nv - BASE_NV, nv + len(Jf)))
        torque_map[:, :nv] = M[BASE_NV:]
        np.negative(Jf[:, BASE_NV:].T, out=torque_map[:, nv:])
        return StepTerms(
            q=q,
            v=v,
            layout=self._layout(len(closed)),
            closed=closed,
            M=M,
            h=np.array(data.nle),
            contact_jacobian=J[:, :3].reshape(-1, nv),
            contact_drift=np.array([a.linear for a in acc]).reshape(-1),  # acc holds them
            contact_position=np.array([data.oMf[f].translation for f in frames]).reshape(-1, 3),
            force_jacobian=Jf,
            com=np.array(data.com[0]),
            com_velocity=np.array(data.vcom[0]),
            com_jacobian=np.array(data.Jcom),
            # the linear rows of A_G are m J_G: their variation times v is m times the drift
            com_drift=(dAg[:3] @ v) / data.mass[0],
            momentum_row=row,
            momentum_drift=float(dAg[ANGULAR_Y] @ v),
            L_y=float(row @ v),
            torque_map=torque_map,
            model=model,
            data=data,
        )
