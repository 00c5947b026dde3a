"""The landing caps of a study or an optimise problem: what each bounds, on made-up rows.

A real sweep with a cap is in tests/experiments/test_sweep_landing.py; the bad values are in
tests/cli/test_bad_input_sweep.py.
"""

from __future__ import annotations

import pytest

from jumpgen.errors import StudyError
from jumpgen.experiments.landing_caps import LandingCaps, cap_cells, parse_landing_caps
from jumpgen.results.sweep_table import flatten

LANDING = {
    "touchdown_time_s": 2.184,
    "peak_force_bw": 11.6,
    "peak_power_w": {"l_knee": 1858.2, "r_knee": 1858.1, "waist_pitch": 190.4},
    "torque_share": {"l_knee": 0.9, "waist_pitch": 1.05},
}
ROW = {"status": "landed", **flatten({"landing": LANDING})}


def _fail(msg: str) -> StudyError:
    return StudyError(msg)


def test_no_cap_by_default() -> None:
    caps = parse_landing_caps({}, _fail)
    assert caps == LandingCaps() and not caps.any and caps.to_dict() == {}
    assert caps.breaks("fell", {}) == ()


def test_each_cap_bounds_its_metric_and_names_the_joint() -> None:
    caps = parse_landing_caps(
        {
            "max_landing_force_bw": 10,
            "max_landing_joint_power_w": 2000.0,
            "max_landing_torque_share": 1.0,
        },
        _fail,
    )
    force, share = caps.breaks("landed", ROW)
    assert force.name == "max_landing_force_bw"
    assert force.text == "landing force 11.6 BW over its 10 BW cap"
    assert force.excess == pytest.approx(0.16)
    assert share.name == "max_landing_torque_share"
    assert share.text == "landing torque share 1.05 at waist_pitch over its 1 cap"
    # the power cap is met by the largest joint's 1858 W; at 1800 W it is not
    power = LandingCaps(max_landing_joint_power_w=1800.0).breaks("landed", ROW)
    assert [b.text for b in power] == ["landing power 1.86e+03 W at l_knee over its 1800 W cap"]
    assert cap_cells(LandingCaps(max_landing_force_bw=12.0), ROW) == {
        "landing_caps_met": True,
        "landing_caps_broken": "",
    }


def test_a_run_that_did_not_land_or_has_no_landing() -> None:
    caps = LandingCaps(must_land=True, max_landing_force_bw=12.0)
    assert [b.name for b in caps.breaks("fell", ROW)] == ["must_land"]
    # no landing measured (a failed run, or one that fell before its touchdown): over the cap
    (must, force) = caps.breaks("failed", {"landing": None})
    assert (must.text, force.text) == (
        "did not land (failed)",
        "no landing force measured (no landing)",
    )
    assert cap_cells(caps, {"status": "failed"})["landing_caps_met"] is False
