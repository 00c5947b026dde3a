"""Calibration search logic on a synthetic knee-power curve (no planning, no physics)."""

from __future__ import annotations

import dataclasses
import math
from types import SimpleNamespace
from typing import Any

import pytest

from jumpgen.config import config_from_dict, default_config, with_value
from jumpgen.errors import CalibrationError, ConfigError, PlanError
from jumpgen.experiments import calibrate as cal
from jumpgen.experiments.scenario_run import CalibrationStep, ScenarioRun
from jumpgen.planning.scenarios import Scenario
from jumpgen.sim import SimStatus
from jumpgen.sim.settled import SettledStates
from jumpgen.wholebody.trajectory import SpeedViolation

KEY = "slip.stroke_amplitude_m"


def _fake(knee_of: Any, calls: list[float], speeding_above: float = 1.0) -> Any:
    def run_scenario(
        robot: Any, cfg: Any, scenario: Scenario, settled: Any, probe: bool = False
    ) -> ScenarioRun:
        assert isinstance(settled, SettledStates)  # one calibration's kept settlings
        assert probe  # the jump alone (the kept run gets its landing: `complete_run`)
        x = cfg.slip.stroke_amplitude_m
        calls.append(x)
        knee, status = knee_of(x)
        sim = SimpleNamespace(
            status=status,
            reason="synthetic",
            metrics=SimpleNamespace(peak_power_w={"knee": knee}),
            reached_apex=status is SimStatus.JUMPED,  # no landing simulated: SimResult's rule
        )
        over = (SpeedViolation("knee", 1.5, 30.0, 15.0),) if x > speeding_above else ()
        res = SimpleNamespace(joint_limit_violations=(), joint_speed_violations=over)
        planned = SimpleNamespace(trajectory=SimpleNamespace(residuals=res))
        return ScenarioRun(scenario, cfg, planned, sim)  # type: ignore[arg-type]

    return run_scenario


def _cfg(target: float, tol: float = 0.01, bracket: tuple[float, float] = (0.02, 0.12)) -> Any:
    cfg = with_value(default_config(), "calibration.knee_power_target_w", target)
    cfg = with_value(cfg, "calibration.tolerance", tol)
    return with_value(cfg, "calibration.bracket", list(bracket))


def _curve(x: float) -> tuple[float, SimStatus]:
    if x < 0.04:
        raise PlanError("no take-off")
    if x > 0.11:
        return 5000.0, SimStatus.FELL
    return 1e4 * (x - 0.03), SimStatus.JUMPED


def test_converges_with_failures_in_the_bracket(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, calls))
    out = cal.calibrate(None, _cfg(523.0), Scenario.NO_SWING)  # type: ignore[arg-type]
    assert out.record.parameter == KEY
    assert abs(out.record.knee_peak_w - 523.0) <= 0.01 * 523.0
    assert out.record.value == pytest.approx(0.0823, abs=1e-3)
    assert out.cfg.slip.stroke_amplitude_m == out.record.value
    assert out.run.calibration == out.record
    assert out.record.iterations == len(set(calls)) == len(calls)  # cached, counted


def test_discontinuity_is_skipped_for_a_real_crossing(monkeypatch: pytest.MonkeyPatch) -> None:
    def curve(x: float) -> tuple[float, SimStatus]:
        # a jump from 2000 W down to 100 W at 0.05 (a spurious sign change), then rising
        if x < 0.05:
            return 2000.0, SimStatus.JUMPED
        return 100.0 + 1e4 * (x - 0.05), SimStatus.JUMPED

    monkeypatch.setattr(cal, "run_scenario", _fake(curve, []))
    out = cal.calibrate(None, _cfg(400.0), Scenario.ARM_SWING)  # type: ignore[arg-type]
    assert out.record.value == pytest.approx(0.08, abs=1e-3)


def test_no_sign_change_names_scenario_range_and_peaks(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, []))
    cfg = with_value(_cfg(5.0), "calibration.if_unreached", "error")
    with pytest.raises(CalibrationError) as info:
        cal.calibrate(None, cfg, Scenario.ADD_SWING)  # type: ignore[arg-type]
    msg = str(info.value)
    assert msg.startswith("add_swing: knee peak power 5 W not reachable")
    assert f"{KEY} in [0.02, 0.12] m" in msg
    assert "simulated knee peaks" in msg and "no jump at 0.02" in msg


def test_bracket_outside_the_parameter_range_is_a_config_error(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, calls))
    with pytest.raises(ConfigError):
        cal.calibrate(None, _cfg(400.0, bracket=(0.3, 0.6)), Scenario.NO_SWING)  # type: ignore[arg-type]
    assert calls == []


def test_record_is_frozen() -> None:
    rec = cal.CalibrationRecord(KEY, 0.05, 3, 400.0)
    with pytest.raises(dataclasses.FrozenInstanceError):
        rec.value = 1.0  # type: ignore[misc]
    assert rec.to_dict() == {
        "parameter": KEY,
        "value": 0.05,
        "iterations": 3,
        "knee_peak_w": 400.0,
        "reached": True,
        "message": "",
        "stop": "",
        "binding_limit": "",
    }


def test_unreached_target_falls_back_to_the_closest_value(monkeypatch: pytest.MonkeyPatch) -> None:
    """Default ``if_unreached = "closest"``: the run goes on, the record says why."""
    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, calls))
    out = cal.calibrate(None, _cfg(5.0), Scenario.ADD_SWING)  # type: ignore[arg-type]
    rec = out.record
    assert not rec.reached and "not reachable" in rec.message and "closest value" in rec.message
    jumped = [x for x in calls if 0.04 <= x <= 0.11]  # where the synthetic curve jumps
    assert rec.value == min(jumped)  # knee = 1e4 (x - 0.03) rises with x: lowest is closest
    assert rec.knee_peak_w == pytest.approx(1e4 * (rec.value - 0.03), rel=1e-9)


def test_plans_over_the_speed_limit_are_skipped(monkeypatch: pytest.MonkeyPatch) -> None:
    """The target is met only where the plan exceeds a velocity limit: not a calibration."""
    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, calls, speeding_above=0.06))
    out = cal.calibrate(None, _cfg(523.0), Scenario.NO_SWING)  # type: ignore[arg-type]
    rec = out.record
    assert not rec.reached and rec.value <= 0.06
    assert "plans over the joint limits at" in rec.message
    allowed = with_value(_cfg(523.0), "calibration.within_joint_limits_only", False)
    calls.clear()
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, calls, speeding_above=0.06))
    assert cal.calibrate(None, allowed, Scenario.NO_SWING).record.reached  # type: ignore[arg-type]


def test_when_nothing_jumps_the_nearest_simulated_run_is_the_result(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A scenario that falls everywhere is a result (status fell), not an aborted command."""
    calls: list[float] = []

    def curve(x: float) -> tuple[float, SimStatus]:
        if x < 0.04:
            raise PlanError("no take-off")
        return 900.0, SimStatus.FELL

    monkeypatch.setattr(cal, "run_scenario", _fake(curve, calls))
    cfg = with_value(_cfg(400.0), KEY, 0.07)
    out = cal.calibrate(None, cfg, Scenario.NO_SWING)  # type: ignore[arg-type]
    simulated = [x for x in calls if x >= 0.04]
    assert out.record.value == min(simulated, key=lambda x: abs(x - 0.07))
    assert out.run.sim.status is SimStatus.FELL
    assert not out.record.reached and "no evaluation jumped" in out.record.message
    assert out.record.message.endswith("fell")


def test_when_nothing_can_be_planned_the_calibration_fails(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def curve(x: float) -> tuple[float, SimStatus]:
        raise PlanError("no take-off")

    monkeypatch.setattr(cal, "run_scenario", _fake(curve, []))
    with pytest.raises(CalibrationError, match="not reachable"):
        cal.calibrate(None, _cfg(400.0), Scenario.NO_SWING)  # type: ignore[arg-type]


def test_a_smooth_curve_is_calibrated_from_the_configured_value_in_few_runs(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # convex and rising, like the simulated knee peak against the stroke; the configured
    # stroke (0.05) is below the root, the upper end (0.12) fails, so one inward step is taken
    def curve(x: float) -> tuple[float, SimStatus]:
        if x > 0.11:
            return math.nan, SimStatus.FELL
        return 100.0 + 5e5 * (x - 0.03) ** 2, SimStatus.JUMPED

    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(curve, calls))
    out = cal.calibrate(None, _cfg(400.0, tol=0.02), Scenario.NO_SWING)  # type: ignore[arg-type]
    root = 0.03 + math.sqrt(300.0 / 5e5)  # 0.05449: knee = 400 W
    assert abs(out.record.knee_peak_w - 400.0) <= 8.0
    assert out.record.value == pytest.approx(root, abs=0.02 * 400.0 / (1e6 * (root - 0.03)))
    assert calls[:3] == pytest.approx([0.05, 0.12, 0.1025])
    assert len(calls) <= 6  # the 9-point scan alone would take 9


def test_a_start_without_a_crossing_falls_back_to_the_scan(monkeypatch: pytest.MonkeyPatch) -> None:
    # falls from 2000 W to 100 W just above the configured value, rises again to 800 W:
    # start (0.05, 2000 W) and the low end (0.02, 2000 W) are on the same side
    def curve(x: float) -> tuple[float, SimStatus]:
        return (2000.0 if x <= 0.055 else 100.0 + 1e4 * (x - 0.055)), SimStatus.JUMPED

    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(curve, calls))
    out = cal.calibrate(None, _cfg(400.0), Scenario.NO_SWING)  # type: ignore[arg-type]
    assert out.record.value == pytest.approx(0.085, abs=1e-3)
    assert calls[:2] == pytest.approx([0.05, 0.02])


def test_progress_reports_each_run_with_its_value_and_knee(monkeypatch: pytest.MonkeyPatch) -> None:
    """Every evaluation is one `CalibrationStep`, numbered 1..iterations, with its numbers."""
    calls: list[float] = []
    monkeypatch.setattr(cal, "run_scenario", _fake(_curve, calls))
    events: list[Any] = []
    out = cal.calibrate(None, _cfg(523.0), Scenario.NO_SWING, events.append)  # type: ignore[arg-type]
    steps = [e for e in events if isinstance(e, CalibrationStep)]
    assert [s.iteration for s in steps] == list(range(1, out.record.iterations + 1))
    assert [s.value for s in steps] == calls  # one step per plan + simulate, in order
    for s in steps:
        assert s.scenario == "no_swing" and s.parameter == KEY and s.unit == "m"
        assert s.target_w == 523.0
        if s.value < 0.04:
            assert s.outcome == "no plan" and math.isnan(s.knee_peak_w)
        elif s.value > 0.11:
            assert s.outcome == "fell" and s.knee_peak_w == 5000.0
        else:
            assert s.outcome == "jumped"
            assert s.knee_peak_w == pytest.approx(1e4 * (s.value - 0.03), rel=1e-12)
    last = steps[-1]
    assert last.value == out.record.value and last.knee_peak_w == out.record.knee_peak_w
    assert f"run {last.iteration}: {KEY} = {last.value:.5g} m: jumped" in str(last)


def test_the_old_key_name_is_refused_naming_the_new_one() -> None:
    with pytest.raises(ConfigError) as err:
        with_value(default_config(), "calibration.feasible_plans_only", False)
    assert "calibration.within_joint_limits_only" in str(err.value)
    with pytest.raises(ConfigError) as err:
        config_from_dict({"calibration": {"feasible_plans_only": True}})
    assert "renamed calibration.within_joint_limits_only" in str(err.value)
    assert "\n" not in str(err.value)


def test_a_probe_within_tolerance_is_kept_only_if_its_run_with_the_landing_counts(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The dynamic search probes the jump; a probe within tolerance is completed with its
    landing and judged again: one whose landing plan is infeasible is a failure, and the
    search goes on to a value whose complete run counts (that run is the one returned)."""
    from jumpgen.experiments import calibrate_dynamic as cd

    def run_of(cfg: Any, scenario: Scenario, feasible: bool, probe: bool) -> ScenarioRun:
        x = cfg.slip.stroke_amplitude_m
        sim = SimpleNamespace(
            status=SimStatus.JUMPED if probe else SimStatus.LANDED,
            reason="synthetic",
            metrics=SimpleNamespace(peak_power_w={"knee": 400.0 * (x / 0.08) ** 3}),
            reached_apex=True,
        )
        res = SimpleNamespace(joint_limit_violations=(), joint_speed_violations=())
        feas = SimpleNamespace(feasible=feasible, violations=())
        planned = SimpleNamespace(trajectory=SimpleNamespace(residuals=res), feasibility=feas)
        return ScenarioRun(scenario, cfg, planned, sim, probe=probe)  # type: ignore[arg-type]

    completed: list[float] = []

    def run_scenario(robot: Any, cfg: Any, scenario: Scenario, settled: Any, probe: bool) -> Any:
        assert probe  # every evaluation probes the jump alone
        return run_of(cfg, scenario, True, True)

    def complete_run(robot: Any, run: ScenarioRun, settled: Any) -> ScenarioRun:
        if not run.probe:  # a complete run is kept as it is (`complete_run`'s rule)
            return run
        completed.append(run.cfg.slip.stroke_amplitude_m)
        # the first value within tolerance has an infeasible landing plan, the next does not
        return run_of(run.cfg, run.scenario, len(completed) > 1, False)

    monkeypatch.setattr(cd, "run_scenario", run_scenario)
    monkeypatch.setattr(cd, "complete_run", complete_run)
    cfg = with_value(_cfg(400.0, tol=0.02, bracket=(0.04, 0.12)), "wholebody.method", "dynamic")
    out = cd.calibrate_dynamic(None, cfg, Scenario.NO_SWING)  # type: ignore[arg-type]
    assert len(completed) == 2 and completed[0] != completed[1]
    assert out.record.reached and out.record.value == completed[1]
    assert not out.run.probe and out.run.sim.status is SimStatus.LANDED
    assert out.run.planned.feasibility.feasible
    assert abs(out.record.knee_peak_w - 400.0) <= 8.0
