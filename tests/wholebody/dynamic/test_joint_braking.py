"""The joint braking bounds: the stacked rows' bounds against the docstring's formula."""

from __future__ import annotations

import math

import numpy as np

from jumpgen.wholebody.dynamic.constraints.joint_braking import JointBraking


def _bound(room_rad: float, vmax: float, b: float, dt: float) -> float:
    """The speed toward a range end that can still brake there: min(v_max, −bΔt + √(…))."""
    room = max(min(room_rad, 1e6), 0.0)
    return min(vmax, -b * dt + math.sqrt((b * dt) ** 2 + 2.0 * b * room))


def test_row_bounds_are_the_formula_and_acceleration_bounds() -> None:
    rng = np.random.default_rng(3)
    n, dt = 7, 1e-3
    lo, hi = -rng.uniform(0.5, 2.0, n), rng.uniform(0.5, 2.0, n)
    lo[2], hi[2] = -np.inf, np.inf  # an unlimited joint: only the velocity limit
    vmax, b = rng.uniform(5.0, 20.0, n), rng.uniform(50.0, 500.0, n)
    braking = JointBraking(np.stack((lo, hi), axis=1), vmax, b, dt)
    q = rng.uniform(-1.0, 1.0, n)
    q[0] = hi[0] + 0.01  # past its upper end: no room toward it
    v = rng.uniform(-3.0, 3.0, n)

    h = braking.row_bounds(q, v)

    up = [(_bound(hi[j] - q[j], vmax[j], b[j], dt) - v[j]) / dt for j in range(n)]
    down = [(_bound(q[j] - lo[j], vmax[j], b[j], dt) + v[j]) / dt for j in range(n)]
    np.testing.assert_allclose(h, np.array(up + down), rtol=1e-12, atol=1e-9)
    assert h[0] == -v[0] / dt  # no room: q̇⁺ ≤ 0
    lower, upper = braking.acceleration_bounds(q, v)
    assert np.array_equal(h, np.concatenate((upper, -lower)))  # the same numbers
