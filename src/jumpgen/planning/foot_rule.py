"""Foot posture rule (§II-E): which foot pitch to ask for, given the current state.

Branches in priority order (the first that applies wins):

1. ``"free"`` in flight: no foot control (pitch and rate NaN).
2. ``"tiptoe"`` in the tiptoe phase: the planned transition onto the tiptoe (quintic from 0 at
   the tiptoe start to ``foot.tiptoe_pitch_rad`` at take-off), planned pitch and rate. When the
   heel is already up at the tiptoe start (raised by the ankle-limit rule), the transition
   starts from that pitch instead: ``φ0 + (φ_tip - φ0) s(t)`` with ``s`` the planned quintic
   normalised to [0, 1], so the foot is never pushed back down (no jump in the target).
   When the foot was already rotating at the tiptoe start (free heel rising), its rate
   ``ω0`` and acceleration ``α0`` are blended out over the tiptoe phase,
   ``+ ω0 T h1(τ) + α0 T² h2(τ)`` with the quintic Hermite bases
   ``h1(τ) = τ - 6τ³ + 8τ⁴ - 3τ⁵`` (``h1'(0) = 1``) and ``h2(τ) = τ² (1 - τ)³ / 2``
   (``h2''(0) = 1``), both zero with their first two derivatives at take-off and otherwise
   zero at the start, so the target pitch, rate and acceleration are continuous at the
   tiptoe start and the end state is the plan's.
3. ``"ankle_limit"``: the ankle is dorsiflexed beyond the threshold
   ``limit + foot.ankle_threshold_margin_rad`` (dorsiflexion is negative), by the excess
   ``x = threshold - ankle``; target pitch = current foot pitch + ``r(x)``, rate 0, i.e.
   raise the heel by the excess. ``r`` is the paper's ``max(0, x)`` rounded over the entry
   band ``b = foot.ankle_entry_band_rad`` centred on the threshold,
   ``r(x) = (x + b/2)² / (2b)`` for ``|x| < b/2`` (``r = x`` beyond it, ``r ≥ max(0, x)``),
   so the branch starts at ``x = -b/2`` with zero heel raise and zero slope: the commanded
   heel rate ``foot_gain · r(x)`` is C¹ in time and the planned accelerations do not step.
   With ``b = 0`` this is the paper's switch at the threshold (the knee acceleration then
   jumped by ≈ 120 rad/s² within 2 ms).
4. ``"parallel"``: the heel is lower than the toe by more than the contact tolerance (it would
   sink into the ground): keep the foot parallel to the ground, target pitch 0, rate 0.
5. ``"flat"``: heel on the ground (within the contact tolerance) before the tiptoe: pitch 0,
   rate 0.
6. ``"ankle_limit"`` released gradually: heel up and the ankle less than
   ``foot.ankle_release_band_rad`` beyond the entry band: hold the current pitch (rate 0)
   with weight ``w = 3u² - 2u³``, ``u = (x + b/2 + band) / band``: 1 at the entry band's
   end, 0 at the release band's end, with zero slope at both (a linear fade stepped the
   accelerations at both ends). Without the band the rule switched between "ankle_limit" and
   "free" every few steps at the lowest point of the sinking (the free solution lowers the
   heel, the ankle crosses the threshold, the rule raises it again), with joint-rate jumps
   up to 0.9 rad/s per step.
7. ``"free"`` otherwise (heel up, ankle within range): no control, pitch and rate NaN.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

from jumpgen.config.params import FootParams
from jumpgen.vocabulary import Phase

_FLIGHT, _TIPTOE = Phase.FLIGHT, Phase.TIPTOE
"""Looked up once: a member look-up on an enum class costs ~0.25 µs on Python 3.11 (per step)."""

FootMode = Literal["flat", "ankle_limit", "parallel", "free", "tiptoe"]


class FootState(NamedTuple):
    """What the foot rule looks at, at one instant (a named tuple: it is built every step).

    Attributes:
        phase: The phase (`Phase`; the rule reads the tiptoe and the flight).
        ankle_pitch_rad: Ankle pitch [rad] (dorsiflexion < 0).
        foot_pitch_rad: Current foot pitch [rad] (heel up > 0).
        heel_height_m: Heel height above its rest height [m].
        toe_height_m: Toe height above its rest height [m].
        planned_pitch_rad: Planned tiptoe foot pitch at this time [rad].
        planned_rate_rad_s: Planned tiptoe foot pitch rate at this time [rad/s].
        tiptoe_start_pitch_rad: Foot pitch when the tiptoe phase began [rad] (0 before it).
        tiptoe_pitch_rad: Planned foot pitch at take-off [rad] (end of the quintic).
        tiptoe_start_rate_rad_s: Foot pitch rate when the tiptoe phase began [rad/s].
        tiptoe_elapsed_s: Time since the tiptoe start [s].
        tiptoe_duration_s: Tiptoe start to take-off [s] (0: no rate blend).
        tiptoe_start_acc_rad_s2: Foot pitch acceleration when the tiptoe phase began
            [rad/s²].
    """

    phase: str
    ankle_pitch_rad: float
    foot_pitch_rad: float
    heel_height_m: float
    toe_height_m: float
    planned_pitch_rad: float = 0.0
    planned_rate_rad_s: float = 0.0
    tiptoe_start_pitch_rad: float = 0.0
    tiptoe_pitch_rad: float = 0.0
    tiptoe_start_rate_rad_s: float = 0.0
    tiptoe_elapsed_s: float = 0.0
    tiptoe_duration_s: float = 0.0
    tiptoe_start_acc_rad_s2: float = 0.0


class FootTarget(NamedTuple):
    """Foot pitch target (a named tuple: it is built every step).

    Attributes:
        mode: Which branch of the rule applied.
        pitch_rad: Target foot pitch [rad] (NaN when free).
        rate_rad_s: Target foot pitch rate [rad/s] (NaN when free).
        weight: How firmly the target is held, in (0, 1]: 1 for a hard target; below 1 only
            in the release band of the ankle-limit rule, fading to 0 (free) at its end.
    """

    mode: FootMode
    pitch_rad: float
    rate_rad_s: float
    weight: float = 1.0

    @property
    def controlled(self) -> bool:
        """Whether the foot pitch is constrained (every mode but "free")."""
        return self.mode != "free"


def rate_blend(
    rate0: float, elapsed_s: float, duration_s: float, acc0: float = 0.0
) -> tuple[float, float]:
    """Pitch offset [rad] and rate [rad/s] that start at ``rate0`` and ``acc0``, then fade out.

    ``rate0 T h1(τ) + acc0 T² h2(τ)`` and its time derivative ``rate0 h1'(τ) + acc0 T h2'(τ)``
    with ``τ = elapsed / T`` clipped to [0, 1] and the quintic Hermite bases
    ``h1(τ) = τ - 6τ³ + 8τ⁴ - 3τ⁵``, ``h2(τ) = τ² (1 - τ)³ / 2``: offset 0 at both ends, rate
    ``rate0`` and acceleration ``acc0`` [rad/s²] at the start, rate and acceleration 0 at the
    end. (0, 0) when ``T <= 0``.
    """
    if duration_s <= 0.0:
        return 0.0, 0.0
    tau = min(max(elapsed_s / duration_s, 0.0), 1.0)
    h1 = tau * (1.0 + tau * tau * (-6.0 + tau * (8.0 - 3.0 * tau)))
    dh1 = 1.0 + tau * tau * (-18.0 + tau * (32.0 - 15.0 * tau))
    one = 1.0 - tau
    h2 = 0.5 * tau * tau * one * one * one
    dh2 = tau * one * one * (1.0 - 2.5 * tau)
    return (
        duration_s * (rate0 * h1 + acc0 * duration_s * h2),
        rate0 * dh1 + acc0 * duration_s * dh2,
    )


def excess_ramp(excess_rad: float, band_rad: float) -> float:
    """``max(0, x)`` rounded over ``|x| < b/2`` [rad]: ``(x + b/2)² / (2b)`` there (C¹).

    The heel raise of the ankle-limit rule for the excess ``x`` beyond the threshold and the
    entry band ``b``; exactly ``max(0, x)`` when ``b <= 0`` or ``|x| >= b/2``.
    """
    half = 0.5 * band_rad
    if excess_rad >= half:
        return excess_rad
    if excess_rad <= -half:
        return 0.0
    e = excess_rad + half
    return e * e / (2.0 * band_rad)


def _tiptoe_target(state: FootState) -> FootTarget:
    """The planned transition onto the tiptoe, started from the pitch and rate at its start."""
    phi0, tip = state.tiptoe_start_pitch_rad, state.tiptoe_pitch_rad
    if phi0 <= 0.0 or tip <= phi0:
        pitch, rate = state.planned_pitch_rad, state.planned_rate_rad_s
    else:
        scale = (tip - phi0) / tip
        pitch, rate = phi0 + scale * state.planned_pitch_rad, scale * state.planned_rate_rad_s
    d_pitch, d_rate = rate_blend(
        state.tiptoe_start_rate_rad_s,
        state.tiptoe_elapsed_s,
        state.tiptoe_duration_s,
        state.tiptoe_start_acc_rad_s2,
    )
    return FootTarget("tiptoe", pitch + d_pitch, rate + d_rate)


def foot_target(state: FootState, params: FootParams, ankle_lower_limit_rad: float) -> FootTarget:
    """Apply the foot posture rule (pure function; priority order in the module docstring).

    Args:
        state: Current foot/ankle state and the planned tiptoe pitch and rate.
        params: Threshold margin, entry and release bands [rad], heel contact tolerance [m].
        ankle_lower_limit_rad: Ankle dorsiflexion limit (the lower joint limit) [rad].

    Returns:
        The mode and target pitch [rad] and rate [rad/s].
    """
    if state.phase == _FLIGHT:
        return FootTarget("free", math.nan, math.nan)
    if state.phase == _TIPTOE:
        return _tiptoe_target(state)
    threshold = ankle_lower_limit_rad + params.ankle_threshold_margin_rad
    excess = threshold - state.ankle_pitch_rad
    half_entry = 0.5 * params.ankle_entry_band_rad
    if excess > -half_entry:
        raise_rad = excess_ramp(excess, params.ankle_entry_band_rad)
        return FootTarget("ankle_limit", state.foot_pitch_rad + raise_rad, 0.0)
    tol = params.heel_contact_tolerance_m
    if state.heel_height_m + tol < state.toe_height_m:
        return FootTarget("parallel", 0.0, 0.0)
    if state.heel_height_m <= tol:
        return FootTarget("flat", 0.0, 0.0)
    band = params.ankle_release_band_rad
    if band > 0.0 and excess > -half_entry - band:
        u = (excess + half_entry + band) / band
        return FootTarget("ankle_limit", state.foot_pitch_rad, 0.0, u * u * (3.0 - 2.0 * u))
    return FootTarget("free", math.nan, math.nan)
