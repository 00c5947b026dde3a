"""Foot posture rule (§II-E): which foot pitch to ask for, given the current state.

Branches in priority order (the first that applies wins):

1. ``"free"`` in flight: no foot control (pitch and rate NaN).
2. ``"tiptoe"`` in the tiptoe phase: the planned transition onto the tiptoe (quintic from 0 at
   the tiptoe start to ``foot.tiptoe_pitch_rad`` at take-off), planned pitch and rate. When the
   heel is already up at the tiptoe start (raised by the ankle-limit rule), the transition
   starts from that pitch instead: ``φ0 + (φ_tip - φ0) s(t)`` with ``s`` the planned quintic
   normalised to [0, 1], so the foot is never pushed back down (no jump in the target).
3. ``"ankle_limit"``: the ankle is dorsiflexed beyond the threshold
   ``limit + foot.ankle_threshold_margin_rad`` (dorsiflexion is negative); target pitch =
   current foot pitch + the excess ``threshold - ankle``, i.e. raise the heel by the excess;
   rate 0.
4. ``"parallel"``: the heel is lower than the toe by more than the contact tolerance (it would
   sink into the ground): keep the foot parallel to the ground, target pitch 0, rate 0.
5. ``"flat"``: heel on the ground (within the contact tolerance) before the tiptoe: pitch 0,
   rate 0.
6. ``"free"`` otherwise (heel up, ankle within range): no control, pitch and rate NaN.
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


class FootTarget(NamedTuple):
    """Foot pitch target (a named tuple: it is built every step).

    Attributes:
        mode: Which branch of the rule applied.
        pitch_rad: Target foot pitch [rad] (NaN when free).
        rate_rad_s: Target foot pitch rate [rad/s] (NaN when free).
    """

    mode: FootMode
    pitch_rad: float
    rate_rad_s: float

    @property
    def controlled(self) -> bool:
        """Whether the foot pitch is constrained (every mode but "free")."""
        return self.mode != "free"


def _tiptoe_target(state: FootState) -> FootTarget:
    """The planned transition onto the tiptoe, started from the pitch at the tiptoe start."""
    phi0, tip = state.tiptoe_start_pitch_rad, state.tiptoe_pitch_rad
    if phi0 <= 0.0 or tip <= phi0:
        return FootTarget("tiptoe", state.planned_pitch_rad, state.planned_rate_rad_s)
    scale = (tip - phi0) / tip
    return FootTarget(
        "tiptoe", phi0 + scale * state.planned_pitch_rad, scale * state.planned_rate_rad_s
    )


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
    return FootTarget("free", math.nan, math.nan)
