"""The status rules sample by sample (`Monitor`): where a run stops, after the apex or later."""

from __future__ import annotations

import numpy as np
import pytest

from jumpgen.config.params import SimParams
from jumpgen.sim.events import Monitor, Sample, SampleBatch
from jumpgen.sim.status import SimStatus

G = 9.81
DT = 0.001
STAND_Z = 0.9
T_TAKEOFF, V_TAKEOFF = 0.5, 1.0
MOTION_END = 1.5


def hop(t: float) -> tuple[float, float, float]:
    """Ballistic hop from T_TAKEOFF, on the floor before and after: (force [N], z [m], vz)."""
    tau = t - T_TAKEOFF
    if 0.0 <= tau <= 2 * V_TAKEOFF / G:
        return 0.0, STAND_Z + V_TAKEOFF * tau - 0.5 * G * tau**2, V_TAKEOFF - G * tau
    return 500.0, STAND_Z, 0.0


def run(monitor: Monitor, tilt_from_s: float = np.inf) -> float:
    """Feed the hop to `monitor` until it stops; returns the time of the last sample [s]."""
    t = 0.0
    for k in range(round(2.5 / DT)):
        t = k * DT
        force, z, vz = hop(t)
        tilt = 1.5 if t >= tilt_from_s else 0.0
        if monitor.update(Sample(k, t, force, z, vz, tilt, False)):
            break
    monitor.finish()
    return t


def test_a_motion_ending_in_flight_stops_after_the_apex() -> None:
    p = SimParams()
    m = Monitor(p, STAND_Z, MOTION_END)
    t_last = run(m)
    apex = T_TAKEOFF + V_TAKEOFF / G
    assert m.status is SimStatus.JUMPED
    assert m.apex_index is not None and m.apex_index * DT == pytest.approx(apex, abs=DT)
    assert t_last == pytest.approx(apex + p.apex_margin_s, abs=2 * DT)


def test_a_motion_that_lands_runs_to_its_end() -> None:
    p = SimParams()
    m = Monitor(p, STAND_Z, MOTION_END, until_apex=False)
    t_last = run(m)
    assert m.status is SimStatus.JUMPED
    assert m.apex_index is not None and m.apex_index * DT == pytest.approx(0.602, abs=DT)
    assert t_last == pytest.approx(MOTION_END, abs=DT)  # the landing is simulated too
    assert "apex at t = 0.60" in m.reason


def test_a_fall_after_the_landing_is_a_fall() -> None:
    m = Monitor(SimParams(), STAND_Z, MOTION_END, until_apex=False)
    run(m, tilt_from_s=1.0)
    assert m.status is SimStatus.FELL and "t = 1.0000" in m.reason
    # the same fall in a motion that ends in its flight is never seen: it stopped at the apex
    m = Monitor(SimParams(), STAND_Z, MOTION_END)
    run(m, tilt_from_s=1.0)
    assert m.status is SimStatus.JUMPED


def _hop_batch(start: int, stop: int, tilt_from_s: float) -> SampleBatch:
    t = np.arange(start, stop) * DT
    rows = np.array([hop(float(x)) for x in t]).reshape(-1, 3)
    return SampleBatch(
        start=start,
        t=t,
        normal_force_n=rows[:, 0],
        com_z=rows[:, 1],
        com_vz=rows[:, 2],
        trunk_tilt_rad=np.where(t >= tilt_from_s, 1.5, 0.0),
        other_contact=np.zeros(len(t), dtype=bool),
    )


@pytest.mark.parametrize("block", [1, 7, 50, 400])
@pytest.mark.parametrize(("until_apex", "tilt_from_s"), [(True, np.inf), (False, 1.0)])
def test_blocks_of_samples_decide_as_one_sample_at_a_time(
    block: int, until_apex: bool, tilt_from_s: float
) -> None:
    """`Monitor.scan` (what `simulate` calls) stops at the sample `Monitor.update` stops at."""
    one = Monitor(SimParams(), STAND_Z, MOTION_END, until_apex=until_apex)
    t_last = run(one, tilt_from_s)
    blocks = Monitor(SimParams(), STAND_Z, MOTION_END, until_apex=until_apex)
    n, stop = round(2.5 / DT), None
    for start in range(0, n, block):
        stop = blocks.scan(_hop_batch(start, min(start + block, n), tilt_from_s))
        if stop is not None:
            break
    blocks.finish()
    assert stop is not None and stop * DT == t_last
    assert (blocks.status, blocks.reason) == (one.status, one.reason)
    assert (blocks.takeoff_index, blocks.apex_index) == (one.takeoff_index, one.apex_index)
