import dataclasses
import subprocess
import sys

import numpy as np
import pytest

from jumpgen.config.params import ArmParams, FootParams, JumpgenConfig, TiptoeParams
from jumpgen.errors import ConfigError
from jumpgen.planning.angular_momentum import (
    zmp_x_from_momentum,
)
from jumpgen.planning.body import arm_com
from jumpgen.planning.references import plan_references, references_table
from jumpgen.planning.scenarios import Scenario, parse_scenario
from jumpgen.results.schema import REFERENCES_CSV
from planning.closed_forms import centroidal_momentum_rate, origin_momentum_rate


def test_zmp_at_toe_during_tiptoe(refs_all):
    body, refs = refs_all
    for r in refs.values():
        tl = r.phase_plan
        # the ZMP is undefined at take-off itself (vertical ground force 0)
        ts = np.linspace(tl.t_tiptoe, tl.t_takeoff, 300, endpoint=False)
        x, z = r.com_x.sample(ts), r.com_z.sample(ts)
        zmp = zmp_x_from_momentum(body.mass_kg, x.pos, z.pos, x.acc, z.acc, r.L_y.vel(ts))
        margin = JumpgenConfig().tiptoe.zmp_margin_m  # 0: on the toe line
        assert np.max(np.abs(zmp - (body.toe_x_m - margin))) < 1e-6


def test_zmp_margin_is_kept_on_the_tiptoe(body):
    cfg = dataclasses.replace(JumpgenConfig(), tiptoe=TiptoeParams(zmp_margin_m=0.01))
    r = plan_references(body, cfg, Scenario.NO_SWING)
    tl = r.phase_plan
    ts = np.linspace(tl.t_tiptoe, tl.t_takeoff, 300, endpoint=False)
    x, z = r.com_x.sample(ts), r.com_z.sample(ts)
    zmp = zmp_x_from_momentum(body.mass_kg, x.pos, z.pos, x.acc, z.acc, r.L_y.vel(ts))
    assert np.max(np.abs(zmp - (body.toe_x_m - 0.01))) < 1e-6


def test_momentum_integral_consistent(refs_all):
    _, refs = refs_all
    r = refs[Scenario.NO_SWING]
    ts = np.linspace(0, r.phase_plan.t_takeoff, 4001)
    L = r.L_y.pos(ts)
    integral = np.concatenate(
        [[0], np.cumsum(0.5 * np.diff(ts) * (r.L_y.vel(ts)[1:] + r.L_y.vel(ts)[:-1]))]
    )
    np.testing.assert_allclose(L, integral, atol=1e-5)
    tt = r.phase_plan.t_tiptoe
    for f in (r.L_y.pos, r.L_y.vel, r.L_y.acc):  # C² across the tiptoe start
        assert abs(f(tt - 1e-10) - f(tt + 1e-10)) < 1e-5


def test_momentum_zero_at_start(refs_all):
    _, refs = refs_all
    for r in refs.values():
        assert abs(r.L_y.pos(0.0)) < 1e-12 and abs(r.L_y.vel(0.0)) < 1e-12
        assert abs(r.L_y.acc(0.0)) < 1e-12


def _quintic(**kw):
    return dataclasses.replace(
        JumpgenConfig(), tiptoe=TiptoeParams(momentum_profile="quintic", **kw)
    )


def test_quintic_profile_is_zero_at_the_tiptoe_start(body):
    r = plan_references(body, _quintic(), Scenario.NO_SWING)
    assert abs(r.L_y.pos(r.phase_plan.t_tiptoe)) < 1e-12


def _zmp_x(body, r, ts):
    x, z = r.com_x.sample(ts), r.com_z.sample(ts)
    return zmp_x_from_momentum(body.mass_kg, x.pos, z.pos, x.acc, z.acc, r.L_y.vel(ts))


@pytest.fixture(scope="module")
def ramp_refs():
    from planning.conftest import make_body

    body = make_body()
    cfg = dataclasses.replace(JumpgenConfig(), tiptoe=TiptoeParams(momentum_profile="zmp_ramp"))
    return {s: plan_references(body, cfg, s) for s in Scenario}


def test_zmp_ramp_moves_the_zmp_from_the_com_to_the_toe(body, ramp_refs):
    """Eq. 3 inverted on the ramp's plan: Z_x = C_x + σ(s) d, σ the quintic smoothstep."""
    for r in ramp_refs.values():
        tl = r.phase_plan
        ts = np.linspace(tl.t_jump + 1e-3, tl.t_tiptoe, 400)
        s = (ts - tl.t_jump) / (tl.t_tiptoe - tl.t_jump)
        sigma = 10 * s**3 - 15 * s**4 + 6 * s**5  # closed form, written out here
        cx = r.com_x.pos(ts)
        d = r.zmp_x_m - r.com_x.pos(tl.t_tiptoe)
        np.testing.assert_allclose(_zmp_x(body, r, ts), cx + sigma * d, atol=1e-9)
        assert np.all(np.diff(r.L_y.pos(ts)) < 0)  # the floor pushes, the toe is ahead


def test_zmp_ramp_momentum_is_the_integral_of_its_rate(ramp_refs):
    """L_y against scipy's adaptive quadrature of L̇_y; L̇, L̈ against finite differences,
    and C² at the tiptoe start (the ramp's end)."""
    from scipy.integrate import quad

    r = ramp_refs[Scenario.ARM_SWING]
    tt = r.phase_plan.t_tiptoe
    for f in (r.L_y.pos, r.L_y.vel, r.L_y.acc):
        assert abs(f(tt - 1e-10) - f(tt + 1e-10)) < 1e-5
    t0, t1 = r.phase_plan.t_jump, r.phase_plan.t_takeoff
    rng = np.random.default_rng(3)
    for t in rng.uniform(t0, t1, 8):
        ref, _ = quad(lambda u: float(r.L_y.vel(u)), t0, t, epsabs=1e-12, limit=200)
        assert abs(float(r.L_y.pos(t)) - ref) < 1e-6  # the SLIP ODE tolerance
        h = 1e-6
        fd = (r.L_y.pos(t + h) - r.L_y.pos(t - h)) / (2 * h)
        assert abs(fd - r.L_y.vel(t)) < 1e-5 * max(1.0, abs(r.L_y.vel(t)))
        fd2 = (r.L_y.vel(t + h) - r.L_y.vel(t - h)) / (2 * h)
        assert abs(fd2 - r.L_y.acc(t)) < 1e-4 * max(1.0, abs(r.L_y.acc(t)))


def test_takeoff_anchor_needs_the_quintic_profile():
    from jumpgen.config.io import config_from_dict

    with pytest.raises(ConfigError) as err:
        config_from_dict({"tiptoe": {"momentum_anchor": "takeoff", "momentum_profile": "zmp_ramp"}})
    assert err.value.key == "tiptoe.momentum_anchor"
    cfg = config_from_dict({"tiptoe": {"momentum_anchor": "takeoff"}})
    assert cfg.tiptoe.momentum_profile == "quintic"


def test_takeoff_anchor_gives_zero_at_takeoff(body):
    cfg = _quintic(momentum_anchor="takeoff")
    r = plan_references(body, cfg, Scenario.NO_SWING)
    assert abs(r.L_y.pos(r.phase_plan.t_takeoff)) < 1e-9


def test_origin_and_centroidal_forms_agree():
    rng = np.random.default_rng(0)
    m, cx, cz, ax, az, zx = 60, *rng.normal(size=5)
    # L_origin = L_com + (C × P)_y, (C × P)_y = cz*px - cx*pz; d/dt = cz*m*ax - cx*m*az
    d_cross = cz * m * ax - cx * m * az
    lhs = origin_momentum_rate(m, cx, ax, az, zx)
    rhs = centroidal_momentum_rate(m, cx, cz, ax, az, zx) + d_cross
    assert abs(lhs - rhs) < 1e-9


def test_zmp_from_momentum_inverts_the_centroidal_form():
    rng = np.random.default_rng(1)
    m, cx, cz, ax, az, zx = 60, *rng.normal(size=(5, 50))
    dL = centroidal_momentum_rate(m, cx, cz + 1.0, ax, az, zx)
    np.testing.assert_allclose(zmp_x_from_momentum(m, cx, cz + 1.0, ax, az, dL), zx, atol=1e-9)


def test_arm_com_sign_and_derivatives(body):
    arm = body.arm
    hang = arm_com(arm, 0.0, 0.0)
    assert float(hang.z) < 0 and abs(float(hang.x)) < 1e-12
    fwd = arm_com(arm, -np.pi / 2, 0.0)  # shoulder flexion: arm forward
    assert float(fwd.x) > 0
    t, h = np.linspace(0, 1, 20), 1e-6
    qs, qe = lambda t: 0.5 * np.sin(3 * t), lambda t: -0.3 * t**2
    k = arm_com(arm, qs(t), qe(t), 1.5 * np.cos(3 * t), -0.6 * t, -4.5 * np.sin(3 * t), -0.6)
    zp, zm = arm_com(arm, qs(t + h), qe(t + h)).z, arm_com(arm, qs(t - h), qe(t - h)).z
    np.testing.assert_allclose((zp - zm) / (2 * h), k.vz, atol=1e-7)
    vzp = arm_com(arm, qs(t + h), qe(t + h), 1.5 * np.cos(3 * (t + h)), -0.6 * (t + h)).vz
    vzm = arm_com(arm, qs(t - h), qe(t - h), 1.5 * np.cos(3 * (t - h)), -0.6 * (t - h)).vz
    np.testing.assert_allclose((vzp - vzm) / (2 * h), k.az, atol=1e-6)


def test_arm_keyframe_outside_range(body):
    cfg = dataclasses.replace(
        JumpgenConfig(), arm=ArmParams(shoulder_keyframes_rad=(0.0, 1.5, -2.4))
    )
    with pytest.raises(ConfigError) as err:
        plan_references(body, cfg, Scenario.ARM_SWING)
    assert err.value.key == "arm.shoulder_keyframes_rad"
    assert "-3.1" in str(err.value) and "1" in err.value.allowed


def test_arm_references_per_scenario(refs_all):
    _, refs = refs_all
    a = ArmParams()
    ns, add = refs[Scenario.NO_SWING], refs[Scenario.ADD_SWING]
    assert ns.shoulder.pos(0.3) == a.shoulder_keyframes_rad[0]
    t_jump = add.phase_plan.t_jump  # keyframe times count from the start of the jump proper
    assert abs(add.shoulder.pos(t_jump + a.low_time_s) - a.shoulder_keyframes_rad[1]) < 1e-12
    assert add.slip.t_takeoff == ns.slip.t_takeoff  # Add Swing keeps the No Swing COM
    assert refs[Scenario.ARM_SWING].slip.v_takeoff > ns.slip.v_takeoff


def test_table_columns_and_phases(refs_all):
    _, refs = refs_all
    r = refs[Scenario.ARM_SWING]
    tab = references_table(r, 500.0)
    # the columns references.csv is written with (the one schema of the results folder)
    assert tuple(tab) == tuple(c.name for c in REFERENCES_CSV.columns)
    n = tab["t"].size
    assert all(v.shape == (n,) for v in tab.values())
    assert tab["t"][-1] == r.phase_plan.t_takeoff
    assert set(tab["phase"]) == {"shift", "sinking", "push_off", "tiptoe", "flight"}
    tip = FootParams().tiptoe_pitch_rad
    assert tab["foot_pitch"][0] == 0.0 and abs(tab["foot_pitch"][-1] - tip) < 1e-12
    assert abs(tab["com_x"][-1] - (0.15 + TiptoeParams().com_offset_m)) < 1e-12


def test_timeline(refs_all):
    _, refs = refs_all
    tl = refs[Scenario.NO_SWING].phase_plan
    assert tl.phase_at(0.0) == "shift" and tl.phase_at(tl.t_takeoff) == "flight"
    assert tl.phase_at(tl.t_jump + 1e-9) == "sinking"
    assert abs((tl.t_takeoff - tl.t_tiptoe) / (tl.t_takeoff - tl.t_jump) - 0.3) < 1e-12
    assert tl.phase_at(0.5 * (tl.t_lowest + tl.t_tiptoe)) == "push_off"


def test_scenarios_parse():
    assert parse_scenario("arm-swing") is Scenario.ARM_SWING
    assert parse_scenario("no_swing") is Scenario.NO_SWING
    assert Scenario.ADD_SWING.cli_name == "add-swing" and Scenario.ADD_SWING.key == "add_swing"
    with pytest.raises(ConfigError, match="no-swing, add-swing, arm-swing"):
        parse_scenario("swing")


def test_no_pinocchio_or_mujoco_import():
    code = (
        "import sys, jumpgen.planning, jumpgen.planning.references; "
        "bad = [m for m in ('pinocchio', 'mujoco', 'jumpgen.robot') if m in sys.modules]; "
        "sys.exit(1 if bad else 0)"
    )
    assert subprocess.run([sys.executable, "-c", code], check=False).returncode == 0
