"""The landing table of tables.md (`landing_table`), from summary.json's ``landing`` entries."""

from __future__ import annotations

from jumpgen.report.paper_tables import landing_table, table_markdown
from jumpgen.vocabulary import ScenarioKey

LANDED = {
    "touchdown_time_s": 2.181,
    "touchdown_velocity_mps": -2.17,
    "touchdown_velocity_x_mps": 0.016,
    "peak_force_bw": 11.38,
    "time_to_standstill_s": 0.872,
    "torque_share": {"l_knee": 0.9, "l_hip_pitch": 0.6, "l_ankle_roll": None},
    "saturated_share": 0.0,
    "com_drift_m": 0.041,
    "foot_slide_m": 0.004,
    "max_base_pitch_rad": 0.257,
    "given_way_share": 0.0,
}


def _summary(landing: object) -> dict[str, object]:
    return {
        "scenarios": {
            ScenarioKey.NO_SWING: {"status": "landed", "landing": LANDED},
            ScenarioKey.ARM_SWING: {"status": "fell", "landing": landing},
        }
    }


def test_each_scenarios_landing_is_a_column() -> None:
    fell = dict(LANDED, time_to_standstill_s=None)
    table = landing_table(_summary(fell))
    assert table is not None
    assert table.headers == ["", ScenarioKey.NO_SWING, ScenarioKey.ARM_SWING]
    rows = {row[0]: row[1:] for row in table.rows}
    assert rows["status"] == ["landed", "fell"]
    assert rows["time to standstill [s]"] == ["0.872", "–"]
    assert rows["largest torque / limit"][0] == "0.90 (l_knee)"
    assert rows["peak ground force [body weights]"][0] == "11.38"
    assert "landed" in table_markdown(table)


def test_without_a_simulated_landing_there_is_no_table() -> None:
    summary = {"scenarios": {ScenarioKey.NO_SWING: {"status": "jumped", "landing": None}}}
    assert landing_table(summary) is None
    assert landing_table(_summary(None)) is not None  # one scenario with a landing is enough
