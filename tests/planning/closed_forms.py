"""Closed forms the planner is checked against (independent of the code under test)."""

from __future__ import annotations

import math

import numpy as np

from jumpgen.planning.trajectory import FloatArray
from jumpgen.vocabulary import GRAVITY_M_S2


def forced_oscillator(
    t: FloatArray | float, amplitude_m: float, period_s: float, mass_kg: float, stiffness: float
) -> FloatArray:
    """Closed-form Eq. 1 during the stroke, ``x(0) = ẋ(0) = 0``, non-resonant.

    ``x = A ω²/(ω² - Ω²) (-sin Ωt + (Ω/ω) sin ωt)`` with ``ω = √(k/m)``, ``Ω = 2π/T``.

    Args:
        t: Times within the stroke [s].
        amplitude_m: Stroke amplitude ``A`` [m].
        period_s: Stroke period ``T`` [s].
        mass_kg: Mass ``m`` [kg].
        stiffness: Spring stiffness ``k`` [N/m].

    Returns:
        Displacement ``x`` from standing [m].
    """
    t = np.asarray(t, dtype=float)
    w, W = math.sqrt(stiffness / mass_kg), 2 * math.pi / period_s
    return amplitude_m * w**2 / (w**2 - W**2) * (-np.sin(W * t) + W / w * np.sin(w * t))


def centroidal_momentum_rate(
    mass_kg: float,
    c_x: FloatArray,
    c_z: FloatArray,
    a_x: FloatArray,
    a_z: FloatArray,
    zmp_x: FloatArray | float,
    zmp_z: float = 0.0,
) -> FloatArray:
    """``L̇_y`` about the COM [kg·m²/s²] for a ZMP and COM motion.

    Args:
        mass_kg: Total mass [kg].
        c_x: COM x [m].
        c_z: COM z [m].
        a_x: COM x acceleration [m/s²].
        a_z: COM z acceleration [m/s²].
        zmp_x: ZMP x [m].
        zmp_z: ZMP height [m] (ground: 0).
    """
    fz = mass_kg * (GRAVITY_M_S2 + np.asarray(a_z))
    return np.asarray(-fz * (zmp_x - np.asarray(c_x)) + (zmp_z - np.asarray(c_z)) * mass_kg * a_x)


def origin_momentum_rate(
    mass_kg: float,
    c_x: FloatArray,
    a_x: FloatArray,
    a_z: FloatArray,
    zmp_x: FloatArray | float,
    zmp_z: float = 0.0,
) -> FloatArray:
    """``L̇ᴼ_y`` about the world origin [kg·m²/s²], Eq. 3 with the typo corrected."""
    fz = mass_kg * (GRAVITY_M_S2 + np.asarray(a_z))
    return np.asarray(
        -fz * zmp_x + mass_kg * GRAVITY_M_S2 * np.asarray(c_x) + zmp_z * mass_kg * np.asarray(a_x)
    )
