"""Calibration on the real planner and simulator (No Swing, short cases)."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config import default_config, with_value
from jumpgen.errors import CalibrationError
from jumpgen.experiments.calibrate import calibrate
from jumpgen.experiments.scenario_run import run_scenario
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot

KEY = "slip.stroke_amplitude_m"

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def probe(robot: Robot) -> tuple[float, float, float]:
    """A 2 mm bracket near the default amplitude where the knee peak rises or falls smoothly.

    Returns (low, high, target), the target between the knee peaks at both ends. The plan
    is not smooth everywhere in the amplitude (a jump of the knee peak between neighbours is
    a discontinuity, not a crossing); without a smooth bracket near the default, the target
    is the knee peak at the default amplitude itself (found by the first scan point).
    """
    cfg = default_config()
    x0 = cfg.slip.stroke_amplitude_m
    knees: dict[float, float | None] = {}

    def knee(x: float) -> float | None:
        x = round(x, 6)
        if x not in knees:
            # the jump alone, as the calibration probes it (its landing is not simulated)
            run = run_scenario(robot, with_value(cfg, KEY, x), Scenario.NO_SWING, probe=True)
            knees[x] = run.sim.metrics.peak_power_w["knee"] if run.sim.jumped else None
        return knees[x]

    for k in (0, -2, 2, -4, 4):
        a = x0 + 0.001 * k
        ka, km, kb = knee(a), knee(a + 0.001), knee(a + 0.002)
        if ka is None or km is None or kb is None:
            continue
        lo, hi = min(ka, kb), max(ka, kb)
        if 1.1 * lo < hi < 1.6 * lo and lo < km < hi:
            return a, a + 0.002, float(np.sqrt(ka * kb))
    k0 = knee(x0)
    assert k0 is not None, "the default amplitude does not jump"
    return x0, x0 + 0.002, k0


def test_calibration_converges_and_reproduces(robot: Robot, probe: tuple[float, ...]) -> None:
    a, b, target = probe
    cfg = with_value(default_config(), "calibration.knee_power_target_w", target)
    cfg = with_value(cfg, "calibration.tolerance", 0.2)
    cfg = with_value(cfg, "calibration.bracket", [a, b])
    out = calibrate(robot, cfg, Scenario.NO_SWING)
    rec = out.record
    assert rec.parameter == KEY and a <= rec.value <= b
    assert abs(rec.knee_peak_w - target) <= 0.2 * target
    assert rec.iterations >= 1
    # the kept run is simulated with its landing, its jump measured whole
    assert out.run.sim.reached_apex and out.run.sim.landing is not None
    assert not out.run.probe and out.cfg.slip.stroke_amplitude_m == rec.value
    again = run_scenario(robot, out.cfg, Scenario.NO_SWING)
    assert again.sim.metrics.peak_power_w["knee"] == pytest.approx(rec.knee_peak_w, rel=1e-9)


def test_unreachable_target_raises(robot: Robot, probe: tuple[float, ...]) -> None:
    a, b, _ = probe
    cfg = with_value(default_config(), "calibration.knee_power_target_w", 1e5)
    cfg = with_value(cfg, "calibration.bracket", [a, b])
    cfg = with_value(cfg, "calibration.if_unreached", "error")
    with pytest.raises(CalibrationError) as info:
        calibrate(robot, cfg, Scenario.NO_SWING)
    msg = str(info.value)
    assert msg.startswith("no_swing: knee peak power 100000 W not reachable")
    assert f"{KEY} in [{a:g}, {b:g}] m" in msg
