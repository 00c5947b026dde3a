"""The references the dynamic step tracks, sampled with their accelerations on the step grid."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from jumpgen.planning.references import References
from jumpgen.planning.trajectory import Samples


@dataclass(frozen=True)
class DynamicReferences:
    """References at ``t_k = k / rate`` up to the planned take-off (position, rate, acceleration).

    Attributes:
        t: Time [s], (n,).
        com: COM x and z [m], [m/s], [m/s²]: each (n, 2) in ``pos``, ``vel``, ``acc``.
        L_y: L_y [kg·m²/s] and its rate [N·m] (``pos``, ``vel``), (n,).
        shoulder: Shoulder pitch [rad] (held at the initial keyframe when ``hold_arms``).
        elbow: Elbow pitch [rad] (the same).
        foot_pitch: The planned foot pitch (heel up > 0) [rad].
    """

    t: np.ndarray
    com: Samples
    L_y: Samples
    shoulder: Samples
    elbow: Samples
    foot_pitch: Samples


def _held(s: Samples) -> Samples:
    return Samples(np.full_like(s.pos, s.pos[0]), np.zeros_like(s.vel), np.zeros_like(s.acc))


def sample_dynamic_references(
    refs: References, rate_hz: float, hold_arms: bool
) -> DynamicReferences:
    """Sample ``refs`` every ``1 / rate_hz`` from 0 to the planned take-off (inclusive)."""
    n = int(np.floor(refs.phase_plan.t_takeoff * rate_hz + 1e-9)) + 1
    t = np.arange(n) / rate_hz
    cx, cz = refs.com_x.sample(t), refs.com_z.sample(t)
    com = Samples(
        np.column_stack((cx.pos, cz.pos)),
        np.column_stack((cx.vel, cz.vel)),
        np.column_stack((cx.acc, cz.acc)),
    )
    sh, el = refs.shoulder.sample(t), refs.elbow.sample(t)
    if hold_arms:
        sh, el = _held(sh), _held(el)
    return DynamicReferences(t, com, refs.L_y.sample(t), sh, el, refs.foot_pitch.sample(t))
