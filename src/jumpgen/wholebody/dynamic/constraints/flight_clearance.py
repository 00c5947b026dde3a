"""In flight no contact point sinks below its take-off height while the COM is above its own.

The plan's own check (`jumpgen.dynamics.feasibility`, ``clearance``) asks every contact
sphere to stay at or above its height at the last loaded sample while the ballistic COM is
above its take-off height: a foot below it would strike the floor again before the landing
(the ankle still plantarflexing at take-off swings the toes down). As `JointBraking` keeps a
joint inside its range, the point keeps a vertical velocity it can still stop with ``b``
before its floor height ``z_0``: ``ż⁺ ≥ ż_min = −(√((b Δt)² + 2 b (z − z_0)) − b Δt)``. As in
`contact`, the step the integrator takes (``v⁺ = v + q̈ Δt``, ``q⁺ = q ⊕ v⁺ Δt``) moves the
point by ``Δz = Δt J_z v⁺ + ½ Δt² J̇_z v⁺ + O(Δt³)``, so the row is
``J_z q̈ ≥ (ż_min − J_z v) / Δt − ½ J̇_z q̇`` (the foot's arc would otherwise sink it a few
micrometres a step); a point found below ``z_0`` is lifted back with ``ż_min = (z_0 − z) / τ``.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pinocchio as pin

from jumpgen.wholebody.dynamic.terms import StepTerms
from jumpgen.wholebody.limits.limit import Constraint

#: The vertical deceleration a foot point is assumed to reach toward its floor height [m/s²].
CLEARANCE_BRAKING_M_S2 = 20.0
#: The rows stay on until the COM is this far below its take-off height [m] (the check's
#: ballistic return time is taken from a finite-difference velocity: a margin for it).
CLEARANCE_COM_MARGIN_M = 0.005
#: Time constant of the return of a point found below its floor height [s].
CLEARANCE_TIME_CONSTANT_S = 0.01


class FlightClearance:
    """One row per contact point in flight: ``−J_z q̈ ≤ −(ż_min − J_z v)/Δt + ½ J̇_z q̇``.

    Args:
        model: The robot's Pinocchio model.
        frames: Pinocchio frame id of every contact point's sphere centre.
        dt_s: The integration step Δt [s].
        braking_m_s2: The vertical braking deceleration ``b`` [m/s²].
    """

    def __init__(
        self,
        model: pin.Model,
        frames: Sequence[int],
        dt_s: float,
        braking_m_s2: float = CLEARANCE_BRAKING_M_S2,
    ) -> None:
        self._model, self._data = model, model.createData()
        self._frames = tuple(frames)
        self._dt, self._b = dt_s, braking_m_s2
        self._floor = np.full(len(self._frames), -np.inf)
        self._com_z = np.inf

    def heights_m(self, q: np.ndarray) -> np.ndarray:
        """The sphere centres' heights [m] at configuration ``q``, (n_points,)."""
        pin.framesForwardKinematics(self._model, self._data, q)
        return np.array([self._data.oMf[f].translation[2] for f in self._frames])

    def set_target(self, q_takeoff: np.ndarray, q_stance: np.ndarray | None = None) -> None:
        """Floor heights and COM height from the last loaded configuration ``q_takeoff``.

        With ``q_stance`` (a planned landing) a point's floor height is the lower of its
        take-off height and its height in the stance: a heel raised at take-off may come
        down to the floor for a flat-footed landing, not through it.
        """
        floor = self.heights_m(q_takeoff)
        if q_stance is not None:
            floor = np.minimum(floor, self.heights_m(q_stance))
        self._floor = floor
        self._com_z = float(pin.centerOfMass(self._model, self._data, q_takeoff)[2])

    def active(self, terms: StepTerms) -> bool:
        """Whether the COM is still above its take-off height (less the margin)."""
        return bool(terms.com[2] >= self._com_z - CLEARANCE_COM_MARGIN_M)

    def compute_qp_inequalities(self, terms: StepTerms) -> Constraint:
        """The rows (none once the COM is back at its take-off height)."""
        n_x = terms.layout.n_x
        if not self.active(terms):
            return Constraint(np.zeros((0, n_x)), np.zeros(0))
        b, dt = self._b, self._dt
        G = np.zeros((len(self._frames), n_x))
        h = np.zeros(len(self._frames))
        for i, frame in enumerate(self._frames):
            z = float(terms.data.oMf[frame].translation[2])
            room = z - self._floor[i]
            if room >= 0.0:
                w_min = -(np.sqrt((b * dt) ** 2 + 2.0 * b * room) - b * dt)
            else:
                w_min = -room / CLEARANCE_TIME_CONSTANT_S
            w = terms.frame_velocity(frame)[2]
            drift = terms.frame_drift(frame)[2]
            G[i, terms.layout.acc] = -terms.frame_jacobian(frame)[2]
            h[i] = -((w_min - w) / dt - 0.5 * drift)
        return Constraint(G, h)
