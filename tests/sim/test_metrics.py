"""Metric definitions on synthetic tables (known answers, no physics)."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.sim.metrics import MetricInputs, tiptoe_share
from jumpgen.sim.status import SimStatus

SITES = ("l_toe", "r_toe", "l_heel", "r_heel")
R = 0.02


def _inputs(jump_start: int = 0) -> MetricInputs:
    return MetricInputs(
        status=SimStatus.JUMPED,
        takeoff_index=None,
        apex_index=None,
        roles={},
        sites=SITES,
        radius_m=R,
        threshold_n=1.0,
        zmp_tolerance_m=0.01,
        raised_sites=SITES[2:],
        tiptoe_points=("toe",),
        raised_points=("heel",),
        jump_start_index=jump_start,
        heel_lift_m=0.002,
    )


def _table(heel_up_from: int, n: int = 100) -> dict[str, np.ndarray]:
    """Heels on the floor (loaded) until `heel_up_from`, then 5 mm up and unloaded."""
    up = np.arange(n) >= heel_up_from
    heel_z = np.where(up, R + 0.005, R)
    return {
        "pos:l_heel_z": heel_z,
        "pos:r_heel_z": heel_z,
        "grf_heel_z": np.where(up, 0.0, 200.0),
        "grf_toe_z": np.full(n, 400.0),
    }


@pytest.mark.parametrize("start,up,expected", [(0, 70, 0.3), (50, 70, 0.6), (50, 100, 0.0)])
def test_tiptoe_share_counts_raised_unloaded_heels(start: int, up: int, expected: float) -> None:
    assert tiptoe_share(_table(up), _inputs(start), slice(start, 100)) == pytest.approx(expected)


def test_unloaded_but_flat_heel_is_not_tiptoe() -> None:
    """A heel that carries no load but still touches the floor is not on the tiptoe."""
    tab = _table(100)
    tab["grf_heel_z"] = np.zeros(100)
    assert tiptoe_share(tab, _inputs(), slice(0, 100)) == 0.0


def test_empty_rows_give_nan() -> None:
    assert np.isnan(tiptoe_share(_table(0), _inputs(), slice(10, 10)))
