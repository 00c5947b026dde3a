"""The landing's references against closed forms and an ODE integration; its phase segments."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from jumpgen.config import LandingParams
from jumpgen.errors import PlanError
from jumpgen.planning.landing import (
    LandingTarget,
    SpringDamperDrop,
    Touchdown,
    plan_landing,
    touchdown_from_flight,
)
from jumpgen.planning.phase_plan import ContactNames, make_events, plan_phases
from jumpgen.vocabulary import GRAVITY_M_S2, Phase

G = GRAVITY_M_S2
MASS_KG, Z_TD_M, V_TD_M_S = 60.0, 0.92, -2.2


def _ode(k: float, zeta: float, t_end: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """m z̈ = −k (z − z_td) − c ż − m g from (z_td, v_td), integrated numerically (t, z, ż)."""
    c = 2.0 * zeta * math.sqrt(k * MASS_KG)

    def rhs(_t: float, y: np.ndarray) -> list[float]:
        return [y[1], (-k * (y[0] - Z_TD_M) - c * y[1]) / MASS_KG - G]

    ts = np.linspace(0.0, t_end, 20001)
    sol = solve_ivp(rhs, (0.0, t_end), [Z_TD_M, V_TD_M_S], t_eval=ts, rtol=1e-11, atol=1e-13)
    return sol.t, sol.y[0], sol.y[1]


@pytest.mark.parametrize("zeta", [0.5, 1.0, 1.6])
def test_the_drop_is_the_spring_damper_ode_to_its_lowest_point(zeta: float) -> None:
    k = 15000.0
    drop = SpringDamperDrop(0.0, Z_TD_M, V_TD_M_S, k, zeta, MASS_KG)
    t, z, v = _ode(k, zeta, 1.5)
    inside = t <= drop.t_end
    np.testing.assert_allclose(drop.pos(t[inside]), z[inside], atol=1e-8)
    np.testing.assert_allclose(drop.vel(t[inside]), v[inside], atol=1e-7)
    # the lowest point: the ODE's first zero of ż after touchdown (interpolated)
    i = int(np.flatnonzero(v >= 0.0)[0])
    t_zero = t[i - 1] - v[i - 1] * (t[i] - t[i - 1]) / (v[i] - v[i - 1])
    assert drop.has_lowest
    assert drop.t_end == pytest.approx(t_zero, abs=1e-6)
    # the ground force m (g + z̈) from the ODE's own right-hand side, its peak and time
    c = 2.0 * zeta * math.sqrt(k * MASS_KG)
    force = -k * (z - Z_TD_M) - c * v
    np.testing.assert_allclose(drop.force_n(t[inside]), force[inside], atol=1e-4)
    peak, at = drop.peak_force()
    j = int(np.argmax(np.where(inside, force, -np.inf)))
    assert peak == pytest.approx(force[j], rel=1e-6)
    assert at == pytest.approx(t[j], abs=2e-4)


def test_critically_damped_the_peak_is_the_dampers_at_touchdown() -> None:
    """ζ = 1: F(0) = c |v_td| = 2 √(k m) |v_td| is the largest force (the jerk is negative)."""
    k = 12000.0
    drop = SpringDamperDrop(1.0, Z_TD_M, V_TD_M_S, k, 1.0, MASS_KG)
    peak, at = drop.peak_force()
    assert peak == pytest.approx(2.0 * math.sqrt(k * MASS_KG) * abs(V_TD_M_S), rel=1e-12)
    assert at == 1.0
    w, x0 = math.sqrt(k / MASS_KG), G * MASS_KG / k
    b = V_TD_M_S + w * x0
    assert drop.t_end - 1.0 == pytest.approx(V_TD_M_S / (w * b), rel=1e-12)  # ẋ = 0


def test_underdamped_the_peak_is_after_touchdown_below_the_critical_one() -> None:
    k = 15000.0
    soft, critical = (SpringDamperDrop(0.0, Z_TD_M, V_TD_M_S, k, z, MASS_KG) for z in (0.5, 1.0))
    (f_soft, t_soft), (f_crit, _) = soft.peak_force(), critical.peak_force()
    assert 0.0 < t_soft < soft.t_end
    assert f_soft < f_crit
    # deeper: the lowest point of the softer damper is lower
    assert soft.pos(soft.t_end) < critical.pos(critical.t_end)


def test_touchdown_is_on_the_ballistic_path() -> None:
    td = touchdown_from_flight(1.5, (0.1, 1.0), (0.05, 1.2), 0.92, L_y=-3.0)
    tau = td.t_s - 1.5
    assert 1.0 + 1.2 * tau - 0.5 * G * tau**2 == pytest.approx(0.92, abs=1e-12)
    assert td.com_vel_m_s[1] == pytest.approx(1.2 - G * tau, abs=1e-12)
    assert td.com_m[0] == pytest.approx(0.1 + 0.05 * tau, abs=1e-12)
    assert td.L_y == -3.0
    with pytest.raises(PlanError, match="apex"):
        touchdown_from_flight(0.0, (0.0, 0.5), (0.0, 0.1), 0.92)


def test_the_landing_ends_at_rest_over_the_support_with_no_momentum() -> None:
    td = Touchdown(2.0, (0.12, Z_TD_M), (0.04, V_TD_M_S), L_y=-3.0)
    target = LandingTarget(0.10, 0.93, (0.0, 0.5))
    params = LandingParams()
    ref = plan_landing(td, target, params, MASS_KG, (0.2, 0.1))
    spans = ref.phase_spans()
    assert [s[0] for s in spans] == [Phase.LANDING, Phase.RECOVERY, Phase.STANDING]
    assert spans[0][1] == 2.0 and spans[-1][2] == ref.t_end_s
    assert all(a[2] == b[1] for a, b in itertools.pairwise(spans))
    assert ref.t_recovered_s - ref.t_lowest_s == pytest.approx(params.recovery_s)
    assert ref.t_end_s - ref.t_recovered_s == pytest.approx(params.standing_s)
    ts = np.linspace(ref.t_touchdown_s, ref.t_end_s, 4001)
    com = ref.com(ts)
    # continuous position and velocity (finite differences bounded by the sampled rates)
    dt = ts[1] - ts[0]
    assert np.max(np.abs(np.diff(com.pos, axis=0))) <= np.max(np.abs(com.vel)) * dt * 1.01
    np.testing.assert_allclose(com.pos[0], [0.12, Z_TD_M])
    np.testing.assert_allclose(com.vel[0], [0.04, V_TD_M_S])
    np.testing.assert_allclose(com.pos[-1], [0.10, 0.93], atol=1e-12)
    np.testing.assert_allclose(com.vel[-1], 0.0, atol=1e-12)
    # the lowest point is at rest, and the recovery rises without passing the stance height
    assert float(ref.com_z.vel(ref.t_lowest_s)) == pytest.approx(0.0, abs=1e-9)
    rec = ts[(ts >= ref.t_lowest_s)]
    assert np.all(np.diff(ref.com_z.pos(rec)) >= -1e-12)
    assert float(np.max(ref.com_z.pos(rec))) <= 0.93 + 1e-12
    L = ref.momentum(ts)
    assert L.pos[0] == -3.0 and L.pos[-1] == pytest.approx(0.0, abs=1e-12)
    posture = ref.posture(np.array([ref.t_touchdown_s, ref.t_end_s]))
    np.testing.assert_allclose(posture.pos, [[0.2, 0.1], [0.0, 0.5]], atol=1e-12)
    # the reference force: the drop's on the absorption
    np.testing.assert_allclose(
        ref.ground_force_n(ts[ts <= ref.t_lowest_s]), ref.drop.force_n(ts[ts <= ref.t_lowest_s])
    )
    assert ref.peak_force_n() == pytest.approx(ref.drop.peak_force()[0])


def test_a_landing_needs_a_falling_com_and_matching_postures() -> None:
    params = LandingParams()
    with pytest.raises(PlanError, match="rises"):
        plan_landing(Touchdown(0.0, (0.0, 0.9), (0.0, 0.1)), LandingTarget(0.0, 0.9), params, 60.0)
    with pytest.raises(PlanError, match="stance angles"):
        plan_landing(
            Touchdown(0.0, (0.0, 0.9), (0.0, -1.0)), LandingTarget(0.0, 0.9, (0.1,)), params, 60.0
        )


def test_the_phase_plan_takes_the_landing_after_its_flight() -> None:
    names = ContactNames(("toe", "heel"), ("toe",))
    plan = plan_phases(make_events(0.4, 0.8, 0.3, t_jump=0.2), names, 0.5)
    assert plan.touchdown_s is None
    flown = plan.with_flight_from(0.8, 1.2)
    landed = flown.with_landing(
        [(Phase.LANDING, 1.2, 1.3), (Phase.RECOVERY, 1.3, 1.9), (Phase.STANDING, 1.9, 2.9)],
        names.all,
    )
    assert landed.touchdown_s == 1.2
    assert landed.phases[-4:] == (Phase.FLIGHT, Phase.LANDING, Phase.RECOVERY, Phase.STANDING)
    assert landed.segments[-1].contacts == frozenset({"toe", "heel"})
    assert landed.phase_at(1.25) is Phase.LANDING and landed.phase_at(2.5) is Phase.STANDING
    with pytest.raises(PlanError, match="does not end in"):
        landed.with_landing([(Phase.STANDING, 2.9, 3.0)], names.all)
    with pytest.raises(PlanError, match="contiguous"):
        flown.with_landing([(Phase.LANDING, 1.3, 1.4)], names.all)
