"""The planned landing: touchdown from the flight, the spring-damper absorption, recovery, standing.

The landing's references (the project's extension, docs/method.md "The landing"), in the
`pos/vel/acc(t)` protocol of `jumpgen.planning.trajectory`:

- **touchdown** (`touchdown_from_flight`): the ballistic COM from its take-off state meets the
  landing posture's COM height (the feet just on the floor);
- **absorption** (`Phase.LANDING`, `SpringDamperDrop`): the COM height rides a virtual leg
  spring of stiffness ``k`` and damping ratio ``ζ``, unloaded at touchdown,
  ``m z̈ = −k (z − z_td) − c ż − m g`` with ``c = 2 ζ √(k m)``, until its lowest point
  (``ż = 0``); the ground force is ``m (g + z̈)``;
- **recovery** (`Phase.RECOVERY`): a quintic from rest at the lowest point up to the stance
  COM height at rest (the spring released there: the force steps from ``m (g + z̈_low)`` to
  ``m g``; a quintic starting with the spring's acceleration would overshoot the stance);
- **standing** (`Phase.STANDING`): held.

Horizontally the COM goes from its touchdown state to rest over the support's centre and the
centroidal angular momentum ``L_y`` to zero, both by quintics over absorption and recovery; the
joints blend from their touchdown posture to the stance by one quintic share ``s(t)`` 0 → 1.

`LandingReference` is the one container of these references: the dynamic resolution
(`jumpgen.wholebody.dynamic`) plans the landing with it, and the simulation's landing
controller (`jumpgen.sim`) takes its targets from it. Everything here is numpy only.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from jumpgen.config import LandingParams
from jumpgen.errors import PlanError
from jumpgen.planning.quintic import QuinticSegment
from jumpgen.planning.trajectory import (
    ClampedTrajectory,
    ConstantTrajectory,
    FloatArray,
    Samples,
    Trajectory,
)
from jumpgen.vocabulary import GRAVITY_M_S2, Phase

#: With no lowest point (an overdamped spring slower than the fall), the absorption ends
#: after this many of its slowest time constants (the COM then within e⁻⁶ of its rest).
SETTLE_TIME_CONSTANTS = 6.0


@dataclass(frozen=True)
class Touchdown:
    """The COM's state at touchdown.

    Attributes:
        t_s: Touchdown time [s].
        com_m: COM (x, z) [m], world.
        com_vel_m_s: COM velocity (x, z) [m/s].
        L_y: Centroidal angular momentum about +y [kg·m²/s].
    """

    t_s: float
    com_m: tuple[float, float]
    com_vel_m_s: tuple[float, float]
    L_y: float = 0.0


@dataclass(frozen=True)
class LandingTarget:
    """Where the landing ends: the stance over the support.

    Attributes:
        com_x_m: COM x at rest over the support's centre [m], world.
        com_z_m: The stance COM height [m].
        posture_rad: The stance joint angles the posture blends to [rad] (any joint order;
            the same order as `LandingReference.posture_start_rad`).
    """

    com_x_m: float
    com_z_m: float
    posture_rad: tuple[float, ...] = ()


def touchdown_from_flight(
    t_takeoff_s: float,
    com_takeoff_m: tuple[float, float],
    vel_takeoff_m_s: tuple[float, float],
    landing_com_z_m: float,
    L_y: float = 0.0,
) -> Touchdown:
    """Touchdown on the ballistic COM path: the first time after take-off it is at ``z_td``.

    ``z(τ) = z0 + v_z τ − g τ² / 2 = z_td`` gives
    ``τ = (v_z + √(v_z² + 2 g (z0 − z_td))) / g``; x moves at the take-off ``v_x``.

    Args:
        t_takeoff_s: Take-off time [s].
        com_takeoff_m: COM (x, z) at take-off [m].
        vel_takeoff_m_s: COM velocity (x, z) at take-off [m/s].
        landing_com_z_m: The landing posture's COM height with the feet just on the floor [m].
        L_y: Centroidal angular momentum in flight (conserved) [kg·m²/s].

    Raises:
        PlanError: The flight's apex is below ``landing_com_z_m``.
    """
    (x0, z0), (vx, vz) = com_takeoff_m, vel_takeoff_m_s
    g = GRAVITY_M_S2
    disc = vz * vz + 2.0 * g * (z0 - landing_com_z_m)
    if disc < 0.0:
        raise PlanError(
            f"landing: the flight's apex {z0 + vz * vz / (2 * g):.4f} m is below the landing "
            f"posture's COM height {landing_com_z_m:.4f} m"
        )
    tau = (vz + math.sqrt(disc)) / g
    return Touchdown(
        t_s=t_takeoff_s + tau,
        com_m=(x0 + vx * tau, landing_com_z_m),
        com_vel_m_s=(vx, vz - g * tau),
        L_y=L_y,
    )


class SpringDamperDrop(ClampedTrajectory):
    """COM height from touchdown on a spring-damper unloaded at touchdown.

    With ``x = z − z_eq``, ``z_eq = z_td − g/ω²``, ``ω = √(k/m)``:
    ``ẍ + 2ζω ẋ + ω² x = 0``, ``x(0) = g/ω²``, ``ẋ(0) = v_td``. The solution is
    ``x = A e^{r₁τ} + B e^{r₂τ}`` with ``r₁,₂ = −ζω ± ω√(ζ² − 1)`` (complex for ζ < 1) and
    ``x = (x₀ + (v₀ + ωx₀) τ) e^{−ωτ}`` for ζ = 1. Its domain ends at the lowest point, the
    first ``τ > 0`` with ``ẋ = 0`` (`lowest_time_s`), or, when the COM creeps to rest without
    one, after `SETTLE_TIME_CONSTANTS` of its slowest time constant.

    Args:
        t0: Touchdown time [s].
        z0: COM height at touchdown [m].
        v0: Vertical COM velocity at touchdown [m/s] (< 0, falling).
        stiffness_n_per_m: Spring stiffness k [N/m].
        damping_ratio: ζ [-], > 0.
        mass_kg: Body mass m [kg].
    """

    def __init__(
        self,
        t0: float,
        z0: float,
        v0: float,
        stiffness_n_per_m: float,
        damping_ratio: float,
        mass_kg: float,
    ) -> None:
        if not (stiffness_n_per_m > 0 and damping_ratio > 0 and mass_kg > 0):
            raise PlanError("landing: stiffness, damping ratio and mass must be positive")
        self.mass_kg = float(mass_kg)
        self.omega = math.sqrt(stiffness_n_per_m / mass_kg)
        self.zeta = float(damping_ratio)
        self.x0 = GRAVITY_M_S2 / self.omega**2
        self.v0 = float(v0)
        self.z_eq = float(z0) - self.x0
        self.critical = math.isclose(self.zeta, 1.0, rel_tol=0.0, abs_tol=1e-12)
        w, z = self.omega, self.zeta
        root = np.sqrt(complex(z * z - 1.0))
        self.r1, self.r2 = -z * w + w * root, -z * w - w * root
        if not self.critical:
            self.A = (self.v0 - self.r2 * self.x0) / (self.r1 - self.r2)
            self.B = self.x0 - self.A
        self.t_start = float(t0)
        low = self.lowest_time_s()
        self.has_lowest = low is not None
        settle = SETTLE_TIME_CONSTANTS / min(abs(self.r1.real), abs(self.r2.real))
        self.t_end = self.t_start + float(low if low is not None else settle)

    def _x(self, tau: FloatArray, order: int) -> FloatArray:
        """The n-th derivative of x at ``tau`` (from touchdown) [m/sⁿ]."""
        if self.critical:
            w, x0, b = self.omega, self.x0, self.v0 + self.omega * self.x0
            # dⁿ/dτⁿ (x0 + b τ) e^{−ωτ} = (−ω)ⁿ (x0 + b τ) e^{−ωτ} + n (−ω)ⁿ⁻¹ b e^{−ωτ}
            e = np.exp(-w * tau)
            return np.asarray(
                ((-w) ** order * (x0 + b * tau) + order * (-w) ** (order - 1) * b) * e
            )
        value = self.A * self.r1**order * np.exp(self.r1 * tau) + self.B * self.r2**order * np.exp(
            self.r2 * tau
        )
        return np.asarray(np.real(value), dtype=float)

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        x = self._x(np.asarray(t, dtype=float) - self.t_start, order)
        return x + self.z_eq if order == 0 else x

    def _first_zero(self, order: int) -> float | None:
        """The first τ > 0 where derivative ``order`` (1 or 3) of x is zero, if any [s]."""
        if self.critical:
            w, x0, b = self.omega, self.x0, self.v0 + self.omega * self.x0
            if b == 0.0:
                return None
            tau = order / w - x0 / b  # (−ω)(x0 + bτ) + n b = 0
            return tau if tau > 0.0 else None
        ratio = -(self.B * self.r2**order) / (self.A * self.r1**order)
        if self.zeta < 1.0:  # A r1ⁿ e^{r1 τ} + conj = 0: its angle + ω_d τ = π/2 mod π
            wd = self.r1.imag
            phase = np.angle(self.A * self.r1**order)
            tau = float(np.mod(math.pi / 2.0 - phase, math.pi)) / wd
            return tau if tau > 0.0 else float(math.pi / wd)
        if ratio.real <= 0.0:
            return None
        tau = float(math.log(ratio.real) / (self.r1 - self.r2).real)
        return tau if tau > 0.0 else None

    def lowest_time_s(self) -> float | None:
        """Time from touchdown to the lowest point (``ż = 0``) [s]; None without one."""
        return self._first_zero(1)

    def force_n(self, t: float | FloatArray) -> float | FloatArray:
        """The ground's vertical force ``m (g + z̈)`` at time(s) ``t`` [N]."""
        acc = self.acc(t)
        return self.mass_kg * (GRAVITY_M_S2 + acc)

    def peak_force(self) -> tuple[float, float]:
        """The largest ground force on the domain and its time: ``(F [N], t [s])``.

        ``z̈`` is largest at touchdown, at the end, or where the jerk is zero inside.
        """
        candidates = [0.0, self.t_end - self.t_start]
        tj = self._first_zero(3)
        if tj is not None and tj < candidates[1]:
            candidates.append(tj)
        forces = [float(self.force_n(self.t_start + tau)) for tau in candidates]
        k = int(np.argmax(forces))
        return forces[k], self.t_start + candidates[k]


class PiecewiseTrajectory(ClampedTrajectory):
    """Consecutive trajectories, each on its own domain, as one (the first holds before).

    Args:
        pieces: Trajectories whose domains follow one another (each ends where the next
            starts).
    """

    def __init__(self, pieces: tuple[Trajectory, ...]) -> None:
        if not pieces:
            raise PlanError("a piecewise trajectory needs at least one piece")
        self.pieces = pieces
        self.t_start, self.t_end = pieces[0].t_start, pieces[-1].t_end
        self._starts = np.array([p.t_start for p in pieces])

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        t = np.asarray(t, dtype=float)
        k = np.clip(np.searchsorted(self._starts, t, side="right") - 1, 0, len(self.pieces) - 1)
        out = np.empty_like(t)
        for i, piece in enumerate(self.pieces):
            m = k == i
            if np.any(m):
                f = (piece.pos, piece.vel, piece.acc)[order]
                out[m] = np.asarray(f(t[m]), dtype=float)
        return out


@dataclass(frozen=True)
class LandingReference:
    """The planned landing's references from touchdown to the end of the standing.

    Attributes:
        touchdown: The COM's state at touchdown (from the flight).
        t_lowest_s: End of the absorption (`Phase.LANDING`): the COM at its lowest [s].
        t_recovered_s: End of the recovery (`Phase.RECOVERY`): the COM at the stance height,
            at rest over the support [s].
        t_end_s: End of the standing (`Phase.STANDING`) [s].
        com_x: COM x [m] (quintic to rest over the support's centre, held after).
        com_z: COM z [m] (spring-damper, quintic, held).
        L_y: Centroidal angular momentum [kg·m²/s] (quintic to zero, held).
        posture_share: The joints' share of the way from the touchdown posture to the stance
            (0 → 1, quintic, held) [-].
        posture_start_rad: The joint angles at touchdown [rad].
        posture_end_rad: The stance joint angles [rad] (same order).
        drop: The absorption's spring-damper (its peak force, lowest point, parameters).
    """

    touchdown: Touchdown
    t_lowest_s: float
    t_recovered_s: float
    t_end_s: float
    com_x: Trajectory
    com_z: Trajectory
    L_y: Trajectory
    posture_share: Trajectory
    posture_start_rad: tuple[float, ...]
    posture_end_rad: tuple[float, ...]
    drop: SpringDamperDrop

    @property
    def t_touchdown_s(self) -> float:
        """Touchdown time [s]."""
        return self.touchdown.t_s

    def phase_spans(self) -> tuple[tuple[Phase, float, float], ...]:
        """``(phase, t_start, t_end)`` of landing, recovery and standing [s] (empty ones out)."""
        spans = (
            (Phase.LANDING, self.touchdown.t_s, self.t_lowest_s),
            (Phase.RECOVERY, self.t_lowest_s, self.t_recovered_s),
            (Phase.STANDING, self.t_recovered_s, self.t_end_s),
        )
        return tuple(s for s in spans if s[2] > s[1])

    def com(self, ts: FloatArray) -> Samples:
        """COM (x, z) at the times ``ts`` [s]: pos, vel, acc each (n, 2) [m, m/s, m/s²]."""
        x, z = self.com_x.sample(ts), self.com_z.sample(ts)
        return Samples(
            np.stack([x.pos, z.pos], axis=-1),
            np.stack([x.vel, z.vel], axis=-1),
            np.stack([x.acc, z.acc], axis=-1),
        )

    def momentum(self, ts: FloatArray) -> Samples:
        """``L_y`` [kg·m²/s] and its derivatives at the times ``ts`` [s]."""
        return self.L_y.sample(ts)

    def posture(self, ts: FloatArray) -> Samples:
        """Joint targets at the times ``ts`` [s]: pos [rad], vel, acc, each (n, n_joints)."""
        s = self.posture_share.sample(np.atleast_1d(np.asarray(ts, dtype=float)))
        q0 = np.asarray(self.posture_start_rad, dtype=float)
        dq = np.asarray(self.posture_end_rad, dtype=float) - q0
        return Samples(q0 + s.pos[:, None] * dq, s.vel[:, None] * dq, s.acc[:, None] * dq)

    def ground_force_n(self, ts: FloatArray) -> FloatArray:
        """The vertical ground force the COM references ask for, ``m (g + z̈)`` [N]."""
        return np.asarray(self.drop.mass_kg * (GRAVITY_M_S2 + self.com_z.acc(ts)))

    def peak_force_n(self) -> float:
        """The largest vertical ground force of the references [N] (absorption and recovery)."""
        peak, _ = self.drop.peak_force()
        ts = np.linspace(self.t_lowest_s, self.t_recovered_s, 401)
        return max(peak, float(np.max(self.ground_force_n(ts))))


def plan_landing(
    touchdown: Touchdown,
    target: LandingTarget,
    params: LandingParams,
    mass_kg: float,
    posture_start_rad: tuple[float, ...] = (),
) -> LandingReference:
    """The landing's references from touchdown (see the module docstring).

    Args:
        touchdown: The COM's state at touchdown.
        target: The stance over the support where the landing ends.
        params: The landing's stiffness, damping ratio, recovery and standing times.
        mass_kg: The robot's mass [kg].
        posture_start_rad: The joint angles at touchdown [rad] (``target.posture_rad``'s
            order; empty: no posture blend).

    Raises:
        PlanError: The COM is not falling at touchdown, or the postures differ in length.
    """
    t0 = touchdown.t_s
    (x0, z0), (vx0, vz0) = touchdown.com_m, touchdown.com_vel_m_s
    if not vz0 < 0.0:
        raise PlanError(f"landing: the COM rises at touchdown (v_z = {vz0:.4f} m/s)")
    if len(posture_start_rad) != len(target.posture_rad):
        raise PlanError(
            f"landing: {len(posture_start_rad)} touchdown joint angles for "
            f"{len(target.posture_rad)} stance angles"
        )
    drop = SpringDamperDrop(
        t0, z0, vz0, params.leg_stiffness_n_per_m, params.damping_ratio, mass_kg
    )
    t_low = drop.t_end
    t_rec = t_low + params.recovery_s
    t_end = t_rec + params.standing_s
    z_low = float(drop.pos(t_low))
    v_low = float(drop._eval(np.array([t_low]), 1)[0])
    # from rest at the lowest point (the spring released: the force steps down to m g; a
    # quintic starting with the spring's acceleration there would overshoot the stance)
    rise = QuinticSegment(t_low, t_rec, z_low, v_low, 0.0, target.com_z_m, 0.0, 0.0)
    hold_z = ConstantTrajectory(target.com_z_m, t_rec, t_end)
    com_z = PiecewiseTrajectory((drop, rise, hold_z))
    com_x = QuinticSegment(t0, t_rec, x0, vx0, 0.0, target.com_x_m, 0.0, 0.0)
    L_y = QuinticSegment(t0, t_rec, touchdown.L_y, 0.0, 0.0, 0.0, 0.0, 0.0)
    share = QuinticSegment(t0, t_rec, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)
    return LandingReference(
        touchdown=touchdown,
        t_lowest_s=t_low,
        t_recovered_s=t_rec,
        t_end_s=t_end,
        com_x=_held_until(com_x, t_end),
        com_z=com_z,
        L_y=_held_until(L_y, t_end),
        posture_share=_held_until(share, t_end),
        posture_start_rad=tuple(float(a) for a in posture_start_rad),
        posture_end_rad=tuple(float(a) for a in target.posture_rad),
        drop=drop,
    )


def _held_until(traj: Trajectory, t_end: float) -> Trajectory:
    """``traj`` then its end value held to ``t_end`` [s] (one domain to the standing's end)."""
    if t_end <= traj.t_end:
        return traj
    return PiecewiseTrajectory(
        (traj, ConstantTrajectory(float(traj.pos(traj.t_end)), traj.t_end, t_end))
    )
