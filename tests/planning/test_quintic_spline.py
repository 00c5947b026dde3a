import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from jumpgen.planning.quintic import QuinticSegment, rest_to_rest
from jumpgen.planning.spline import PiecewiseQuintic

val = st.floats(-10, 10)


@settings(max_examples=200, deadline=None)
@given(t0=st.floats(-2, 2), dur=st.floats(0.05, 5), p0=val, v0=val, a0=val, p1=val, v1=val, a1=val)
def test_quintic_boundary_conditions(t0, dur, p0, v0, a0, p1, v1, a1):
    q = QuinticSegment(t0, t0 + dur, p0, v0, a0, p1, v1, a1)
    t1 = t0 + dur
    scale = 1 + abs(p0) + abs(p1) + abs(v0) + abs(v1) + abs(a0) + abs(a1)
    tol = 1e-8 * scale * max(1.0, 1 / dur**2)
    assert abs(q.pos(t0) - p0) < tol and abs(q.pos(t1) - p1) < tol
    assert abs(q.vel(t0) - v0) < tol and abs(q.vel(t1) - v1) < tol
    assert abs(q.acc(t0) - a0) < tol and abs(q.acc(t1) - a1) < tol


def test_quintic_derivatives_consistent():
    q = QuinticSegment(0.0, 1.3, 0.2, -1.0, 3.0, 1.5, 0.5, -2.0)
    t = np.linspace(0.01, 1.29, 50)
    h = 1e-6
    np.testing.assert_allclose((q.pos(t + h) - q.pos(t - h)) / (2 * h), q.vel(t), atol=1e-6)
    np.testing.assert_allclose((q.vel(t + h) - q.vel(t - h)) / (2 * h), q.acc(t), atol=1e-5)


def test_clamping_outside_domain():
    q = rest_to_rest(1.0, 2.0, 0.5, 3.0)
    assert q.pos(0.0) == 0.5 and q.vel(0.0) == 0.0
    assert q.pos(5.0) == 3.0 and q.vel(5.0) == 0.0 and q.acc(5.0) == 0.0
    s = q.sample(np.array([0.0, 1.5, 9.0]))
    assert s.pos.shape == (3,) and s.pos[2] == 3.0
    assert isinstance(q.pos(1.5), float)


@given(
    st.lists(st.floats(-3, 3), min_size=3, max_size=6),
    st.lists(st.floats(0.05, 1.0), min_size=5, max_size=5),
)
@settings(max_examples=50, deadline=None)
def test_spline_passes_keyframes_at_rest(pos, gaps):
    times = np.concatenate([[0.0], np.cumsum(gaps[: len(pos) - 1])])
    sp = PiecewiseQuintic(list(times), pos)
    for t, p in zip(times, pos, strict=True):
        assert abs(sp.pos(float(t)) - p) < 1e-9
        assert abs(sp.vel(float(t))) < 1e-7
        assert abs(sp.acc(float(t))) < 1e-5 * max(1.0, 1 / min(gaps) ** 2)


@given(st.integers(0, 10_000))
@settings(max_examples=30, deadline=None)
def test_spline_equals_closed_form_quintic_segments(seed):
    """scipy's Hermite spline equals the closed-form quintic of each segment (any p, v, a)."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 6))
    times = np.concatenate([[0.0], np.cumsum(rng.uniform(0.1, 1.0, n - 1))])
    p, v, a = rng.normal(size=n), rng.normal(size=n), rng.normal(size=n)
    sp = PiecewiseQuintic(list(times), list(p), list(v), list(a))
    for i in range(n - 1):
        seg = QuinticSegment(times[i], times[i + 1], p[i], v[i], a[i], p[i + 1], v[i + 1], a[i + 1])
        tt = np.linspace(times[i], times[i + 1], 13)[1:-1]
        np.testing.assert_allclose(sp.pos(tt), seg.pos(tt), atol=1e-10)
        np.testing.assert_allclose(sp.vel(tt), seg.vel(tt), atol=1e-9)
        np.testing.assert_allclose(sp.acc(tt), seg.acc(tt), atol=1e-7)
