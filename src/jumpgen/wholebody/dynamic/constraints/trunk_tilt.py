"""The trunk tilt kept below the simulation's fall bound by an acceleration that can still brake.

The tilt ``θ = arccos(R_zz)`` of the trunk link (`jumpgen.robot.trunk`, the simulation's fall
rule) turns at ``θ̇ = uᵀ ω`` with ``ω`` the link's angular velocity and ``u`` the unit axis of
``e_z × z_b`` (``z_b`` the link's z axis in the world): the axis about which the link leans
away from the vertical. As `JointBraking` keeps a joint before its range end, one row keeps
the tilt: after a step of semi-implicit Euler the tilt must still be able to stop before
``θ_max`` (``sim.fall_tilt_rad`` less ``dynamic.tilt_margin_rad``) with the braking
deceleration ``b`` (``dynamic.tilt_braking_rad_s2``), ``θ̇⁺ ≤ −b Δt + √((b Δt)² + 2 b
(θ_max − θ))``, where ``θ̈ = uᵀ (J_ω q̈ + ω̇₀)`` (``ω̇₀`` the drift at ``q̈ = 0``; the turn of
``u`` itself is left out, zero in a sagittal motion). The row is linear in ``q̈``.

Far from the bound the row is inactive and changes no step. Within reach of it the QP slows
the lean; when it cannot (the row is the last tier of a step, the first to give way), the plan
crosses the bound and its feasibility check says so (``tilt``). The stepper adds it up to the
touchdown (the push and the flight), not on a planned landing.
"""

from __future__ import annotations

import numpy as np

from jumpgen.robot.trunk import tilt_from_vertical_rad
from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

#: The angular rows of a (linear, angular) 6-row Jacobian or 6-vector.
_ANGULAR = slice(3, 6)
#: Below this ``|e_z × z_b|`` (an upright link) the lean has no axis; the y axis is used [-].
_UPRIGHT = 1e-9
_Y_AXIS = np.array([0.0, 1.0, 0.0])
_Z_AXIS = np.array([0.0, 0.0, 1.0])


class TrunkTilt:
    """One row bounding the trunk link's tilt acceleration so that it can brake in time.

    Args:
        frame: Pinocchio frame id of the trunk link (`jumpgen.robot.trunk.trunk_frame_id`).
        limit_rad: The tilt the link may reach, ``θ_max`` [rad].
        braking_rad_s2: The deceleration ``b`` it brakes with [rad/s²].
        dt_s: The step [s].
    """

    def __init__(self, frame: int, limit_rad: float, braking_rad_s2: float, dt_s: float) -> None:
        self._frame, self._limit, self._b, self._dt = frame, limit_rad, braking_rad_s2, dt_s
        self._bdt = braking_rad_s2 * dt_s

    @property
    def frame(self) -> int:
        """The trunk link's Pinocchio frame id."""
        return self._frame

    @property
    def limit_rad(self) -> float:
        """``θ_max`` [rad]."""
        return self._limit

    def tilt_rad(self, terms: StepTerms) -> float:
        """The link's tilt from the vertical at the step's configuration [rad]."""
        return float(tilt_from_vertical_rad(terms.frame_rotation(self._frame)[2, 2]))

    def axis(self, terms: StepTerms) -> np.ndarray:
        """``u``: the unit axis about which the link leans from the vertical, world, (3,)."""
        lean = np.cross(_Z_AXIS, terms.frame_rotation(self._frame)[:, 2])
        norm = float(np.linalg.norm(lean))
        return _Y_AXIS if norm < _UPRIGHT else lean / norm

    def speed_bound_rad_s(self, tilt_rad: float) -> float:
        """The largest tilt rate that can still brake before ``θ_max`` from ``tilt_rad`` [rad/s].

        Beyond the bound it is 0 (the row then asks the tilt to stop growing).
        """
        room = max(self._limit - tilt_rad, 0.0)
        return float(np.sqrt(self._bdt**2 + 2.0 * self._b * room) - self._bdt)

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """``uᵀ J_ω q̈ ≤ (θ̇_max − θ̇) / Δt − uᵀ ω̇₀``, one row over ``x = [q̈, f]``."""
        u = self.axis(terms)
        lay = terms.layout
        G = np.zeros((1, lay.n_x))
        G[0, lay.acc] = u @ terms.frame_jacobian(self._frame)[_ANGULAR]
        rate = float(u @ terms.frame_velocity(self._frame)[_ANGULAR])
        drift = float(u @ terms.frame_drift(self._frame)[_ANGULAR])
        bound = self.speed_bound_rad_s(self.tilt_rad(terms))
        return Constraint(G, np.array([(bound - rate) / self._dt - drift]))
