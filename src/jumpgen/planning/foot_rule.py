"""Foot posture rule (§II-E): which foot pitch to ask for, given the current state.

Branches in priority order (the first that applies wins):

1. ``"free"`` in flight: no foot control (pitch and rate NaN).
2. ``"tiptoe"`` in the tiptoe phase: the planned transition onto the tiptoe (quintic from 0 at
   the tiptoe start to ``foot.tiptoe_pitch_rad`` at take-off), planned pitch and rate. When the
   heel is already up at the tiptoe start (raised by the ankle-limit rule), the transition
   starts from that pitch instead: ``φ0 + (φ_tip - φ0) s(t)`` with ``s`` the planned quintic
   normalised to [0, 1], so the foot is never pushed back down (no jump in the target).
   When the foot was already rotating at the tiptoe start (free heel rising), its rate
   ``ω0`` is blended out over the tiptoe phase, ``+ ω0 T h(τ)`` with the quintic Hermite
   ``h(τ) = τ - 6τ³ + 8τ⁴ - 3τ⁵`` (``h = h'' = 0`` at both ends, ``h'(0) = 1``, ``h'(1) = 0``),
   so the target rate is continuous at the tiptoe start as well and the end state is the plan's.
3. ``"ankle_limit"``: the ankle is dorsiflexed beyond the threshold
   ``limit + foot.ankle_threshold_margin_rad`` (dorsiflexion is negative); target pitch =
   current foot pitch + the excess ``threshold - ankle``, i.e. raise the heel by the excess;
   rate 0.
4. ``"parallel"``: the heel is lower than the toe by more than the contact tolerance (it would
   sink into the ground): keep the foot parallel to the ground, target pitch 0, rate 0.
5. ``"flat"``: heel on the ground (within the contact tolerance) before the tiptoe: pitch 0,
   rate 0.
6. ``"ankle_limit"`` released gradually: heel up and the ankle less than
   ``foot.ankle_release_band_rad`` above the threshold: hold the current pitch (rate 0) with
   weight ``w = (threshold + band - ankle) / band``, 1 at the threshold, 0 at the band's end.
   Without the band the rule switched between "ankle_limit" and "free" every few steps at
   the lowest point of the sinking (the free solution lowers the heel, the ankle crosses the
   threshold, the rule raises it again), with joint-rate jumps up to 0.9 rad/s per step.
7. ``"free"`` otherwise (heel up, ankle within range): no control, pitch and rate NaN.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

from jumpgen.config.params import FootParams

FootMode = Literal["flat", "ankle_limit", "parallel", "free", "tiptoe"]


class FootState(NamedTuple):
    """What the foot rule looks at, at one instant (a named tuple: it is built every step).

    Attributes:
        phase: Phase name ("sinking", "push_off", "tiptoe", "flight").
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


def rate_blend(rate0: float, elapsed_s: float, duration_s: float) -> tuple[float, float]:
    """Pitch offset [rad] and rate [rad/s] that start at rate ``rate0`` and fade out.

    ``rate0 T h(τ)`` and ``rate0 h'(τ)`` with ``τ = elapsed / T`` clipped to [0, 1] and the
    quintic Hermite ``h(τ) = τ - 6τ³ + 8τ⁴ - 3τ⁵``: offset 0 at both ends, rate ``rate0`` at
    the start and 0 at the end, zero acceleration at both ends. (0, 0) when ``T <= 0``.
    """
    if duration_s <= 0.0:
        return 0.0, 0.0
    tau = min(max(elapsed_s / duration_s, 0.0), 1.0)
    h = tau * (1.0 + tau * tau * (-6.0 + tau * (8.0 - 3.0 * tau)))
    dh = 1.0 + tau * tau * (-18.0 + tau * (32.0 - 15.0 * tau))
    return rate0 * duration_s * h, rate0 * dh


def _tiptoe_target(state: FootState) -> FootTarget:
    """The planned transition onto the tiptoe, started from the pitch and rate at its start."""
    phi0, tip = state.tiptoe_start_pitch_rad, state.tiptoe_pitch_rad
    if phi0 <= 0.0 or tip <= phi0:
        pitch, rate = state.planned_pitch_rad, state.planned_rate_rad_s
    else:
        scale = (tip - phi0) / tip
        pitch, rate = phi0 + scale * state.planned_pitch_rad, scale * state.planned_rate_rad_s
    d_pitch, d_rate = rate_blend(
        state.tiptoe_start_rate_rad_s, state.tiptoe_elapsed_s, state.tiptoe_duration_s
    )
    return FootTarget("tiptoe", pitch + d_pitch, rate + d_rate)


def foot_target(state: FootState, params: FootParams, ankle_lower_limit_rad: float) -> FootTarget:
    """Apply the foot posture rule (pure function; priority order in the module docstring).

    Args:
        state: Current foot/ankle state and the planned tiptoe pitch and rate.
        params: Threshold margin [rad] and heel contact tolerance [m].
        ankle_lower_limit_rad: Ankle dorsiflexion limit (the lower joint limit) [rad].

    Returns:
        The mode and target pitch [rad] and rate [rad/s].
    """
    if state.phase == "flight":
        return FootTarget("free", math.nan, math.nan)
    if state.phase == "tiptoe":
        return _tiptoe_target(state)
    threshold = ankle_lower_limit_rad + params.ankle_threshold_margin_rad
    if state.ankle_pitch_rad < threshold:
        excess = threshold - state.ankle_pitch_rad
        return FootTarget("ankle_limit", state.foot_pitch_rad + excess, 0.0)
    tol = params.heel_contact_tolerance_m
    if state.heel_height_m + tol < state.toe_height_m:
        return FootTarget("parallel", 0.0, 0.0)
    if state.heel_height_m <= tol:
        return FootTarget("flat", 0.0, 0.0)
    band = params.ankle_release_band_rad
    if band > 0.0 and state.ankle_pitch_rad < threshold + band:
        w = (threshold + band - state.ankle_pitch_rad) / band
        return FootTarget("ankle_limit", state.foot_pitch_rad, 0.0, w)
    return FootTarget("free", math.nan, math.nan)
