"""A missing or malformed results folder raises ResultsError naming what is wrong."""

from __future__ import annotations

import json
import shutil
from collections.abc import Iterator
from pathlib import Path

import pytest

from jumpgen.cli.main import main
from jumpgen.errors import ResultsError
from jumpgen.report import write_report, write_tables
from unprivileged import shared_folder, unprivileged


def test_missing_folder(tmp_path: Path) -> None:
    with pytest.raises(ResultsError, match="not found"):
        write_report(tmp_path / "nope")


def test_missing_summary(results_copy: Path) -> None:
    (results_copy / "summary.json").unlink()
    with pytest.raises(ResultsError, match=r"missing summary\.json \(written by jumpgen"):
        write_tables(results_copy)


def test_malformed_summary(results_copy: Path) -> None:
    (results_copy / "summary.json").write_text("{not json")
    with pytest.raises(ResultsError, match=r"summary\.json is not valid JSON"):
        write_report(results_copy)


def test_summary_without_scenarios(results_copy: Path) -> None:
    (results_copy / "summary.json").write_text('{"robot": {}}')
    with pytest.raises(ResultsError, match=r"summary\.json.*scenarios"):
        write_report(results_copy)


def test_missing_sim_csv(results_copy: Path) -> None:
    (results_copy / "no_swing" / "sim.csv").unlink()
    with pytest.raises(ResultsError) as info:
        write_report(results_copy)
    msg = str(info.value)
    assert f"results folder {results_copy}: missing no_swing/sim.csv" in msg
    assert "jumpgen reproduce or jumpgen run" in msg


def test_missing_plan(results_copy: Path) -> None:
    (results_copy / "arm_swing" / "plan.json").unlink()
    with pytest.raises(ResultsError, match=r"missing arm_swing/plan\.json"):
        write_report(results_copy)


def test_sim_csv_lacking_columns(results_copy: Path) -> None:
    path = results_copy / "add_swing" / "sim.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    keep = [i for i, h in enumerate(header) if h != "zmp_x"]
    path.write_text("\n".join(",".join(line.split(",")[i] for i in keep) for line in lines) + "\n")
    with pytest.raises(ResultsError, match=r"add_swing/sim\.csv lacks columns \['zmp_x'\]"):
        write_report(results_copy)


# --- Corrupt files: one ResultsError, one line, naming the file, nothing written. -------------


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()
    }


def _one_line_error(folder: Path, names: str) -> str:
    """Draw the report of a broken folder: a one-line ResultsError naming `names`, no writes."""
    before = _snapshot(folder)
    with pytest.raises(ResultsError) as info:
        write_report(folder)
    msg = str(info.value)
    assert "\n" not in msg and "\r" not in msg
    assert names in msg
    assert _snapshot(folder) == before
    return msg


def _replace_cell(path: Path, column: str, line: int, cell: str) -> None:
    lines = path.read_text().splitlines()
    j = lines[0].split(",").index(column)
    fields = lines[line - 1].split(",")
    fields[j] = cell
    lines[line - 1] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")


def test_binary_sim_csv(results_copy: Path) -> None:
    path = results_copy / "no_swing" / "sim.csv"
    path.write_bytes(bytes(range(256)) * 16)  # not UTF-8: 0x80 is a continuation byte
    msg = _one_line_error(results_copy, "no_swing/sim.csv")
    assert "not a CSV text file" in msg and "not UTF-8" in msg


def test_sim_csv_of_nul_bytes(results_copy: Path) -> None:
    (results_copy / "arm_swing" / "sim.csv").write_bytes(b"\0" * 4096)  # valid UTF-8, not text
    msg = _one_line_error(results_copy, "arm_swing/sim.csv")
    assert "NUL byte on line 1" in msg


def test_text_cell_in_a_numeric_column(results_copy: Path) -> None:
    path = results_copy / "add_swing" / "sim.csv"
    _replace_cell(path, "com_z", 7, "abc")
    msg = _one_line_error(results_copy, "add_swing/sim.csv")
    assert "column 'com_z', line 7: 'abc' is not a number" in msg


def test_text_cell_in_trajectory(results_copy: Path) -> None:
    _replace_cell(results_copy / "no_swing" / "trajectory.csv", "base_z", 3, "0.9m")
    msg = _one_line_error(results_copy, "no_swing/trajectory.csv")
    assert "column 'base_z', line 3: '0.9m' is not a number" in msg


def test_empty_cell_in_references(results_copy: Path) -> None:
    _replace_cell(results_copy / "arm_swing" / "references.csv", "t", 2, "")
    msg = _one_line_error(results_copy, "arm_swing/references.csv")
    assert "column 't', line 2: '' is not a number" in msg


def test_header_shorter_than_the_rows(results_copy: Path) -> None:
    path = results_copy / "no_swing" / "sim.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    lines[0] = ",".join(header[:-1])
    path.write_text("\n".join(lines) + "\n")
    msg = _one_line_error(results_copy, "no_swing/sim.csv")
    assert f"line 2 has {len(header)} fields, the header has {len(header) - 1}" in msg


def test_trajectory_lacking_joint_columns(results_copy: Path) -> None:
    path = results_copy / "arm_swing" / "trajectory.csv"
    lines = path.read_text().splitlines()
    header = lines[0].split(",")
    keep = [i for i, h in enumerate(header) if "knee" not in h]
    path.write_text("\n".join(",".join(line.split(",")[i] for i in keep) for line in lines) + "\n")
    knees = [h for h in header if "knee" in h and ":" not in h]  # the angle columns
    assert knees
    msg = _one_line_error(results_copy, "arm_swing/trajectory.csv lacks columns")
    assert all(k in msg for k in knees)


def test_header_of_unknown_columns_lists_a_few(results_copy: Path) -> None:
    (results_copy / "no_swing" / "sim.csv").write_text("a,b\n1,2\n3,4\n")
    msg = _one_line_error(results_copy, "no_swing/sim.csv lacks columns ['t', 'com_x'")
    assert "more" in msg and len(msg) < 400


def test_repeated_column(results_copy: Path) -> None:
    path = results_copy / "no_swing" / "references.csv"
    lines = path.read_text().splitlines()
    lines[0] = lines[0].replace("com_x", "com_z", 1)
    path.write_text("\n".join(lines) + "\n")
    msg = _one_line_error(results_copy, "no_swing/references.csv")
    assert "header repeats column 'com_z'" in msg


def test_unterminated_quote(results_copy: Path) -> None:
    path = results_copy / "no_swing" / "sim.csv"
    path.write_text(path.read_text() + '1,"2\n')
    msg = _one_line_error(results_copy, "no_swing/sim.csv")
    assert "malformed CSV" in msg


def test_decreasing_time(results_copy: Path) -> None:
    _replace_cell(results_copy / "no_swing" / "sim.csv", "t", 3, "-1")
    msg = _one_line_error(results_copy, "no_swing/sim.csv")
    assert "column t is not finite and non-decreasing" in msg


@pytest.mark.parametrize(
    ("rel", "data"),
    [
        ("summary.json", b'{"scenarios": {"no_swing": {\n'),
        ("summary.json", bytes(range(256))),
        ("summary.json", b"[" * 100_000),
        ("arm_swing/plan.json", b'{"phase_times_s": {"lowest": 0.2,'),
        ("no_swing/plan.json", b"\xff\xfe{}"),
    ],
    ids=["truncated", "binary", "deeply-nested", "truncated-plan", "binary-plan"],
)
def test_malformed_json(results_copy: Path, rel: str, data: bytes) -> None:
    (results_copy / rel).write_bytes(data)
    msg = _one_line_error(results_copy, f"{rel} is not valid JSON")
    assert str(results_copy) in msg


def test_plan_with_text_segment_times(results_copy: Path) -> None:
    path = results_copy / "no_swing" / "plan.json"
    plan = json.loads(path.read_text())
    plan["phase_plan"][-1]["t_start_s"] = "late"
    path.write_text(json.dumps(plan))
    _one_line_error(results_copy, "no_swing/plan.json lacks phase_plan")


def test_cli_prints_one_line_and_exits_2(
    results_copy: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = results_copy / "no_swing" / "sim.csv"
    path.write_bytes(bytes(range(256)) * 16)
    assert main(["report", str(results_copy)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith("jumpgen report: error: ") and str(path) in err


# --- Outputs that cannot be written. ----------------------------------------------------------


@pytest.fixture()
def shared_copy(results_dir: Path) -> Iterator[Path]:
    """A copy of the results that an unprivileged user can reach (pytest's tmp is 0700)."""
    with shared_folder("jumpgen-ro-") as base:
        out = Path(shutil.copytree(results_dir, base / "out"))
        for p in out.rglob("*"):
            p.chmod(0o755 if p.is_dir() else 0o644)
        out.chmod(0o755)
        yield out


def test_read_only_folder(shared_copy: Path) -> None:
    shared_copy.chmod(0o555)
    before = _snapshot(shared_copy)
    with unprivileged(), pytest.raises(ResultsError) as info:
        write_report(shared_copy)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg.startswith(f"results folder {shared_copy}: read-only")
    assert _snapshot(shared_copy) == before


def test_read_only_tables_alone(shared_copy: Path) -> None:
    shared_copy.chmod(0o555)
    with unprivileged(), pytest.raises(ResultsError, match="read-only"):
        write_tables(shared_copy)
    assert not (shared_copy / "tables.md").exists()


@pytest.mark.parametrize("rel", ["tables.md", "report.html", "figures/com.png"])
def test_read_only_output_file(shared_copy: Path, rel: str) -> None:
    path = shared_copy / rel
    path.parent.mkdir(exist_ok=True)
    path.parent.chmod(0o777)
    path.write_bytes(b"old")
    path.chmod(0o444)
    shared_copy.chmod(0o777)  # the folder itself is writable
    with unprivileged(), pytest.raises(ResultsError) as info:
        write_report(shared_copy)
    msg = str(info.value)
    assert "\n" not in msg
    assert (
        msg == f"results folder {shared_copy}: {rel} is read-only, the report cannot overwrite it"
    )
    assert path.read_bytes() == b"old"
    assert not (shared_copy / "report.html").exists() or rel == "report.html"


def test_read_only_figures_folder(shared_copy: Path) -> None:
    (shared_copy / "figures").mkdir(mode=0o555)
    shared_copy.chmod(0o777)
    with unprivileged(), pytest.raises(ResultsError, match=r": figures is read-only, the report"):
        write_report(shared_copy)


def test_figures_in_the_way(results_copy: Path) -> None:
    (results_copy / "figures").write_text("not a folder")
    _one_line_error(results_copy, "figures is not a folder")


def test_unreadable_sim_csv(shared_copy: Path) -> None:
    (shared_copy / "no_swing" / "sim.csv").chmod(0o000)
    shared_copy.chmod(0o777)
    with unprivileged(), pytest.raises(ResultsError) as info:
        write_report(shared_copy)
    msg = str(info.value)
    assert "\n" not in msg
    assert msg == f"{shared_copy / 'no_swing' / 'sim.csv'}: cannot read (Permission denied)"
