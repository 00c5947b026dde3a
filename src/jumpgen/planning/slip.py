"""Vertical COM from the SLIP model with a linear actuator (§II-B, Eqs. 1-2).

Interpretation (docs/method.md): a mass on a leg spring ``k`` whose upper end is driven by a
linear actuator stroke ``u(t) = -A sin(2πt/T)`` for ``0 <= t <= T`` and ``u = 0`` afterwards.
With displacements measured from standing (static deflection ``mg/k`` removed) the ground
reaction is ``F = mg + k(u - l_2)`` and

* Eq. 1 (arm fixed): ``m ẍ = k(u - x)``;
* Eq. 2 (arm swing): ``m_a l̈_1 + m l̈_2 = k(u - l_2)`` with ``l_1`` the arm's vertical COM
  relative to the shoulder (known in advance), ``l_2`` the body displacement, ``m`` the total
  mass; the COM displacement is ``x = l_2 + (m_a/m)(l_1 - l_1(0))`` and ``m ẍ = F - mg``.

Take-off is the first time ``F`` falls to zero (terminal event).
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from scipy.integrate import solve_ivp

from jumpgen.config.params import SlipParams
from jumpgen.errors import PlanError
from jumpgen.planning.trajectory import ClampedTrajectory, FloatArray, Trajectory
from jumpgen.vocabulary import GRAVITY_M_S2

log = logging.getLogger(__name__)

_RTOL, _ATOL = 1e-10, 1e-12


@dataclass(frozen=True)
class Stroke:
    """Sine stroke of the linear actuator, one period then held at zero.

    Attributes:
        amplitude_m: ``A`` [m].
        period_s: ``T`` [s].
    """

    amplitude_m: float
    period_s: float

    def u(self, t: FloatArray | float) -> FloatArray:
        """Stroke ``u(t)`` [m] (negative first: the spring is relieved, the body sinks)."""
        t = np.asarray(t, dtype=float)
        on = (t >= 0) & (t <= self.period_s)
        return np.where(on, -self.amplitude_m * np.sin(2 * np.pi * t / self.period_s), 0.0)

    def du(self, t: FloatArray | float) -> FloatArray:
        """Stroke rate ``u̇(t)`` [m/s] (zero after the stroke)."""
        t = np.asarray(t, dtype=float)
        w = 2 * np.pi / self.period_s
        on = (t >= 0) & (t < self.period_s)
        return np.where(on, -self.amplitude_m * w * np.cos(w * t), 0.0)


@dataclass(frozen=True)
class ArmLoad:
    """The arm as the upper mass of Eq. 2.

    Attributes:
        mass_kg: Arm mass ``m_a`` [kg].
        height: ``l_1(t)``, arm vertical COM relative to the shoulder [m].
    """

    mass_kg: float
    height: Trajectory


class SlipComTrajectory(ClampedTrajectory):
    """Absolute COM height from the dense ODE solution, on ``[0, t_takeoff]``.

    Acceleration is exact from the model (``z̈ = k(u - l_2)/m``), jerk likewise
    (``z⃛ = k(u̇ - l̇_2)/m``).
    """

    def __init__(
        self,
        dense: Any,
        t_takeoff: float,
        com_z0_m: float,
        mass_kg: float,
        stiffness: float,
        stroke: Stroke,
        arm: ArmLoad | None,
    ) -> None:
        self._dense, self._z0, self._m, self._k = dense, com_z0_m, mass_kg, stiffness
        self._stroke, self._arm = stroke, arm
        self._l10 = arm.height.pos(0.0) if arm is not None else 0.0
        self.t_start, self.t_end = 0.0, float(t_takeoff)

    def body(self, t: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Body displacement ``l_2`` [m] and rate [m/s] inside the domain."""
        y = np.asarray(self._dense(np.asarray(t, dtype=float)))
        return y[0], y[1]

    def _arm_term(self, t: FloatArray, order: int) -> FloatArray:
        if self._arm is None:
            return np.zeros_like(t)
        ratio = self._arm.mass_kg / self._m
        if order == 0:
            return np.asarray(ratio * (self._arm.height.pos(t) - self._l10))
        return np.asarray(ratio * self._arm.height.vel(t))

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        l2, dl2 = self.body(t)
        if order == 2:
            return self._k * (self._stroke.u(t) - l2) / self._m
        return (self._z0 + l2 if order == 0 else dl2) + self._arm_term(t, order)

    def _eval_all(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        l2, dl2 = self.body(t)  # one evaluation of the dense solution for all three orders
        acc = self._k * (self._stroke.u(t) - l2) / self._m
        return self._z0 + l2 + self._arm_term(t, 0), dl2 + self._arm_term(t, 1), acc

    def jerk(self, t: FloatArray) -> FloatArray:
        """COM jerk at times inside the domain [m/s³] (right-hand limit at the stroke end)."""
        t = np.clip(np.asarray(t, dtype=float), self.t_start, self.t_end)
        _, dl2 = self.body(t)
        return np.asarray(self._k * (self._stroke.du(t) - dl2) / self._m)


@dataclass(frozen=True)
class SlipSolution:
    """Result of the SLIP integration up to take-off.

    Attributes:
        t: Time grid [s] (solver steps plus a fine uniform grid).
        com_z: Absolute COM height ``com_z + x`` [m].
        com_vz: COM vertical velocity [m/s].
        com_az: COM vertical acceleration [m/s²].
        body_l2: Body displacement ``l_2`` [m].
        stroke_u: Actuator stroke ``u`` [m].
        grf: Vertical ground reaction ``F`` [N].
        t_takeoff: Take-off time [s].
        v_takeoff: COM vertical velocity at take-off [m/s].
        t_lowest: Time of the lowest COM (end of sinking) [s].
        sink_depth_m: Standing COM height minus the lowest COM height [m].
        rise_m: COM height at take-off minus standing height [m].
        trajectory: COM height as a `Trajectory` on ``[0, t_takeoff]``.
    """

    t: FloatArray
    com_z: FloatArray
    com_vz: FloatArray
    com_az: FloatArray
    body_l2: FloatArray
    stroke_u: FloatArray
    grf: FloatArray
    t_takeoff: float
    v_takeoff: float
    t_lowest: float
    sink_depth_m: float
    rise_m: float
    trajectory: SlipComTrajectory


def _rhs(m: float, k: float, stroke: Stroke, arm: ArmLoad | None) -> Any:
    ma = arm.mass_kg if arm is not None else 0.0

    def f(t: float, y: FloatArray) -> list[float]:
        l1dd = float(arm.height.acc(t)) if arm is not None else 0.0
        return [y[1], (k * (float(stroke.u(t)) - y[0]) - ma * l1dd) / m]

    return f


def _events(m: float, k: float, stroke: Stroke, arm: ArmLoad | None) -> list[Any]:
    ratio = arm.mass_kg / m if arm is not None else 0.0

    def takeoff(t: float, y: FloatArray) -> float:
        return float(m * GRAVITY_M_S2 + k * (float(stroke.u(t)) - y[0]))

    def lowest(t: float, y: FloatArray) -> float:
        return float(y[1]) + (ratio * float(arm.height.vel(t)) if arm is not None else 0.0)

    takeoff.terminal, takeoff.direction = True, -1  # type: ignore[attr-defined]
    lowest.terminal, lowest.direction = False, 1  # type: ignore[attr-defined]
    return [takeoff, lowest]


def _no_takeoff(params: SlipParams, m: float, k: float) -> PlanError:
    return PlanError(
        f"no take-off within slip.max_duration_s = {params.max_duration_s:g} s with "
        f"slip.stroke_amplitude_m = {params.stroke_amplitude_m:g} m and "
        f"slip.stroke_period_s = {params.stroke_period_s:g} s: the leg spring never unloads "
        f"(needs l_2 - u = mg/k = {m * GRAVITY_M_S2 / k:.3f} m); increase the amplitude or "
        f"bring the period nearer the natural period 2π√(m/k) = "
        f"{2 * math.pi * math.sqrt(m / k):.3f} s"
    )


def _unloads_while_sinking(params: SlipParams, t: float, v: float) -> PlanError:
    return PlanError(
        f"the leg unloads at t = {t:.3f} s while the COM still moves at {v:.3f} m/s (not "
        f"upwards): the stroke (slip.stroke_amplitude_m = {params.stroke_amplitude_m:g} m, "
        f"slip.stroke_period_s = {params.stroke_period_s:g} s) retracts faster than free "
        f"fall on the leg spring (slip.stiffness_n_per_m = {params.stiffness_n_per_m:g} N/m; "
        "a stiffer spring unloads sooner); decrease the amplitude, lengthen the period or "
        "soften the spring"
    )


def solve_slip(
    mass_kg: float, com_z_m: float, params: SlipParams, arm: ArmLoad | None = None
) -> SlipSolution:
    """Integrate Eq. 1 (``arm=None`` or a constant arm) or Eq. 2 up to take-off.

    Args:
        mass_kg: Total mass ``m`` [kg] (includes the arm).
        com_z_m: Standing COM height [m].
        params: Stiffness, stroke and the time limit.
        arm: The arm load of Eq. 2 (its height known in advance), or None for Eq. 1.

    Returns:
        The solution up to take-off.

    Raises:
        PlanError: No take-off within ``params.max_duration_s``, or the leg unloads while the
            COM still moves down.
    """
    k = params.stiffness_n_per_m
    stroke = Stroke(params.stroke_amplitude_m, params.stroke_period_s)
    sol = solve_ivp(
        _rhs(mass_kg, k, stroke, arm),
        (0.0, params.max_duration_s),
        [0.0, 0.0],
        method="DOP853",
        rtol=_RTOL,
        atol=_ATOL,
        dense_output=True,
        events=_events(mass_kg, k, stroke, arm),
        max_step=params.stroke_period_s / 50,
    )
    if sol.status != 1 or sol.t_events[0].size == 0:
        raise _no_takeoff(params, mass_kg, k)
    t_to = float(sol.t_events[0][0])
    traj = SlipComTrajectory(sol.sol, t_to, com_z_m, mass_kg, k, stroke, arm)
    v_to = float(traj.vel(t_to))
    if v_to <= 0.0:
        raise _unloads_while_sinking(params, t_to, v_to)
    lows = sol.t_events[1]
    return _package(sol.t, traj, stroke, mass_kg, k, float(lows[0]) if lows.size else None)


def _package(
    t_solver: FloatArray,
    traj: SlipComTrajectory,
    stroke: Stroke,
    m: float,
    k: float,
    t_low: float | None,
) -> SlipSolution:
    t_to = traj.t_end
    t = np.union1d(t_solver[t_solver <= t_to], np.linspace(0.0, t_to, 1001))
    s = traj.sample(t)
    l2, _ = traj.body(t)
    u = stroke.u(t)
    if t_low is None:
        t_low = float(t[int(np.argmin(s.pos))])
    z0 = traj.pos(0.0)
    sol = SlipSolution(
        t=t,
        com_z=s.pos,
        com_vz=s.vel,
        com_az=s.acc,
        body_l2=l2,
        stroke_u=u,
        grf=m * GRAVITY_M_S2 + k * (u - l2),
        t_takeoff=t_to,
        v_takeoff=traj.vel(t_to),
        t_lowest=t_low,
        sink_depth_m=z0 - traj.pos(t_low),
        rise_m=traj.pos(t_to) - z0,
        trajectory=traj,
    )
    log.info(
        "SLIP: take-off at %.3f s, vz %.3f m/s, rise %.3f m, sink %.3f m at %.3f s",
        t_to,
        sol.v_takeoff,
        sol.rise_m,
        sol.sink_depth_m,
        t_low,
    )
    return sol
