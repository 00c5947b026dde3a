import itertools

import numpy as np
import pytest
from scipy.integrate import quad

from jumpgen.config.params import SlipParams
from jumpgen.errors import PlanError
from jumpgen.planning.slip import (
    GRAVITY_M_S2,
    ArmLoad,
    Stroke,
    solve_slip,
)
from jumpgen.planning.trajectory import ConstantTrajectory
from planning.closed_forms import forced_oscillator

M, K = 60.0, 5600.0


@pytest.mark.parametrize("amp,period", [(0.065, 0.5), (0.07, 0.45), (0.1, 0.55), (0.12, 0.5)])
def test_matches_closed_form_during_stance(amp, period):
    sol = solve_slip(M, 0.93, SlipParams(stroke_amplitude_m=amp, stroke_period_s=period))
    t = np.linspace(0, min(period, sol.t_takeoff), 400)
    x = sol.trajectory.pos(t) - 0.93
    assert np.max(np.abs(x - forced_oscillator(t, amp, period, M, K))) < 1e-6


def test_ground_reaction_zero_at_takeoff_positive_before():
    sol = solve_slip(M, 0.93, SlipParams())
    assert abs(sol.grf[-1]) < 1e-6
    assert np.all(sol.grf[:-1] > 0)
    assert sol.v_takeoff > 0


def test_energy_bookkeeping():
    """Actuator work ∫F u̇ dt = Δ(kinetic + gravity + spring energy)."""
    p = SlipParams()
    sol = solve_slip(M, 0.93, p)
    stroke = Stroke(p.stroke_amplitude_m, p.stroke_period_s)
    tr = sol.trajectory
    d = M * GRAVITY_M_S2 / K

    def energy(t: float) -> float:
        x, v = tr.pos(t) - 0.93, tr.vel(t)
        c = d + float(stroke.u(t)) - x
        return 0.5 * M * v**2 + M * GRAVITY_M_S2 * x + 0.5 * K * c**2

    def power(t: float) -> float:
        f = M * GRAVITY_M_S2 + K * (float(stroke.u(t)) - (tr.pos(t) - 0.93))
        return f * float(stroke.du(t))

    t_end = sol.t_takeoff
    edges = [0.0, min(p.stroke_period_s, t_end), t_end]
    work = sum(quad(power, a, b, epsabs=1e-11, limit=200)[0] for a, b in itertools.pairwise(edges))
    assert abs(work - (energy(t_end) - energy(0.0))) < 1e-6
    assert work > 0


def test_constant_arm_reduces_to_eq1():
    p = SlipParams()
    a = solve_slip(M, 0.93, p)
    b = solve_slip(M, 0.93, p, ArmLoad(5.94, ConstantTrajectory(-0.29, 0.0, 5.0)))
    assert abs(a.t_takeoff - b.t_takeoff) < 1e-9
    t = np.linspace(0, a.t_takeoff, 200)
    np.testing.assert_allclose(a.trajectory.pos(t), b.trajectory.pos(t), atol=1e-9)


def test_no_takeoff_raises_with_hint():
    with pytest.raises(PlanError, match=r"stroke_amplitude_m = 0\.02.*period"):
        solve_slip(M, 0.93, SlipParams(stroke_amplitude_m=0.02))


def test_unloading_while_sinking_raises():
    with pytest.raises(PlanError, match="moves"):
        solve_slip(M, 0.93, SlipParams(stroke_amplitude_m=0.15, stroke_period_s=0.5))


def test_takeoff_when_the_leg_spring_is_unloaded():
    """At take-off the body is mg/k above its standing height plus the stroke (Eq. 1)."""
    p = SlipParams()
    sol = solve_slip(M, 0.93, p)
    u_to = float(sol.stroke_u[-1])
    assert abs(sol.body_l2[-1] - u_to - M * 9.81 / p.stiffness_n_per_m) < 1e-6
    assert sol.v_takeoff > 0 and sol.sink_depth_m > 0
    assert sol.t_lowest < sol.t_takeoff
