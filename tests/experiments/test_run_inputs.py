"""The keys a run reads are what decides it: change every other key and the run is the same.

`traced_config` is the sweep's content key (`jumpgen.experiments.sweep`). For each scenario,
one run with the defaults says which keys it read; a second run with every key it did not
read changed (to another allowed value) must read the same keys and give bit-identical
simulation tables and summaries. One read key is changed too, to show the trace is not
trivially "everything" and that a read key does change the run.
"""

from __future__ import annotations

import dataclasses
import json
import pickle
from typing import Any

import numpy as np
import pytest

from jumpgen.config import JumpgenConfig, config_from_dict, config_to_dict, default_config
from jumpgen.config.fields import info_of
from jumpgen.errors import ConfigError
from jumpgen.experiments.run_inputs import input_values, same_inputs, traced_config
from jumpgen.experiments.scenario_run import run_scenario, scenario_summary
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot


def _fields() -> dict[str, dataclasses.Field[Any]]:
    cfg = default_config()
    return {
        f"{sec.name}.{f.name}": f
        for sec in dataclasses.fields(cfg)
        for f in dataclasses.fields(getattr(cfg, sec.name))
    }


def _shifted(value: float, f: dataclasses.Field[Any]) -> float:
    """`value` moved 10 % toward the upper bound (or the lower one, when it would pass it)."""
    info = info_of(f)
    step = 0.1 * (abs(value) or 1.0)
    hi = info.le if info.le is not None else info.lt
    up = value + step
    if hi is not None and not (up < hi or (info.le is not None and up <= hi)):
        return value - step
    return up


def _other(value: Any, f: dataclasses.Field[Any]) -> Any:
    """Another allowed value of a field (None: it has no other)."""
    info = info_of(f)
    if info.choices is not None:
        others = [c for c in info.choices if c != value]
        return others[0] if others else None
    if isinstance(value, bool):
        return not value
    if isinstance(value, int):
        return value + 1 if info.le is None or value + 1 <= info.le else value - 1
    if isinstance(value, list):
        return [_shifted(float(v), f) for v in value]
    return _shifted(float(value), f)


def _changed_outside(keys: set[str]) -> tuple[JumpgenConfig, list[str]]:
    """The defaults with every key outside `keys` that has another value changed."""
    data = config_to_dict(default_config())
    changed = []
    for key, f in _fields().items():
        if key in keys:
            continue
        section, _, name = key.partition(".")
        other = _other(data[section][name], f)
        if other is None:
            continue
        trial = json.loads(json.dumps(data))
        trial[section][name] = other
        try:
            config_from_dict(trial)
        except ConfigError:
            continue
        data = trial
        changed.append(key)
    return config_from_dict(data), changed


def _traced_run(robot: Robot, cfg: JumpgenConfig, scenario: Scenario) -> tuple[Any, set[str]]:
    traced, trace = traced_config(cfg)
    run = run_scenario(robot, traced, scenario)
    summary = scenario_summary(run)
    return (run, summary), set(trace.keys)


@pytest.mark.slow
@pytest.mark.parametrize("scenario", list(Scenario), ids=lambda s: s.key)
def test_keys_outside_the_reads_change_nothing(robot: Robot, scenario: Scenario) -> None:
    (run, summary), reads = _traced_run(robot, default_config(), scenario)
    assert reads < set(_fields())
    if scenario is Scenario.NO_SWING:  # the swing's timing plays no part in No Swing
        assert {"arm.top_time_s", "arm.low_time_s"}.isdisjoint(reads)
        assert "arm.shoulder_keyframes_rad" in reads  # the arms are held at the first keyframe
    else:
        assert {"arm.top_time_s", "arm.low_time_s"} <= reads
    cfg, changed = _changed_outside(reads)
    assert len(changed) >= len(_fields()) - len(reads) - 1  # all but calibration.parameter
    (run2, summary2), reads2 = _traced_run(robot, cfg, scenario)
    assert reads2 == reads
    assert json.dumps(summary2, sort_keys=True) == json.dumps(summary, sort_keys=True)
    assert run2.sim.table.keys() == run.sim.table.keys()
    for name, column in run.sim.table.items():
        assert np.array_equal(np.asarray(run2.sim.table[name]), np.asarray(column), equal_nan=True)
    # a key it reads does change it
    data = config_to_dict(default_config())
    data["slip"]["stiffness_n_per_m"] = 6000.0
    (_, summary3), _ = _traced_run(robot, config_from_dict(data), scenario)
    assert "slip.stiffness_n_per_m" in reads
    assert summary3["jump_height_m"] != summary["jump_height_m"]


def test_what_counts_as_a_read() -> None:
    """Plain reads count, ``dataclasses.replace``'s copy does not (its copy is traced), and a
    pickled section counts whole; `same_inputs` compares values as the JSON rows hold them."""
    cfg, trace = traced_config(default_config())
    assert trace.keys == set()
    slip = dataclasses.replace(cfg.slip, stiffness_n_per_m=7000.0)
    assert trace.keys == set()
    assert slip.stroke_amplitude_m == 0.05 and trace.keys == {"slip.stroke_amplitude_m"}
    with trace.paused():
        assert cfg.tiptoe.fraction == 0.3
    assert trace.keys == {"slip.stroke_amplitude_m"}
    copy = pickle.loads(pickle.dumps(cfg.arm))
    assert copy == default_config().arm
    assert {k for k in trace.keys if k.startswith("arm.")} == {
        f"arm.{f.name}" for f in dataclasses.fields(copy)
    }
    data = config_to_dict(default_config())
    inputs = input_values(data, {"arm.shoulder_keyframes_rad", "slip.stroke_amplitude_m"})
    assert same_inputs(json.loads(json.dumps(data)), json.loads(json.dumps(inputs)))
    data["arm"]["shoulder_keyframes_rad"][2] = -1.7
    assert not same_inputs(data, inputs)
