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


def test_each_contact_set_gets_its_own_braking_acceleration() -> None:
    """The ground's ``b`` of a contact set is asked once and used for that set only."""
    n, dt = 3, 1e-3
    rng_rad = np.array([[-1.0, 1.0]] * n)
    own, flat = np.full(n, 1000.0), np.full(n, 30.0)
    asked: list[tuple[int, ...]] = []

    def of(closed: tuple[int, ...]) -> np.ndarray:
        asked.append(closed)
        return flat if 0 in closed else own

    braking = JointBraking(rng_rad, np.full(n, 20.0), own, dt, of)
    q, v = np.full(n, 0.95), np.full(n, 2.0)  # 0.05 rad from the upper end at 2 rad/s
    for _ in range(3):
        h_flat = braking.row_bounds(q, v, (0, 1))
    h_toe = braking.row_bounds(q, v, (1,))
    assert asked == [(0, 1), (1,)]
    up_flat = (_bound(0.05, 20.0, 30.0, dt) - 2.0) / dt
    np.testing.assert_allclose(h_flat[:n], up_flat, rtol=1e-12)
    assert up_flat < 0.0  # 30 rad/s² cannot stop 2 rad/s in 0.05 rad: it must brake now
    np.testing.assert_allclose(h_toe, braking.row_bounds(q, v), rtol=0, atol=0)  # own b
    np.testing.assert_array_equal(braking.braking_rad_s2((0, 1)), flat)
    np.testing.assert_array_equal(braking.braking_rad_s2(), own)
