"""Results on disk, shared by the experiments and report layers (docs/results-format.md).

The column schema of every CSV file (`schema`), the one CSV reader and writer (`csvfile`),
the JSON writer (`jsonfile`), the one rule for undefined values (`values`), the output-folder
rule (`outdir`) and the copy of the robot files (`robot_files`). Layer order:
``config → robot → results → planning → …``: results imports only config and robot, so the
simulation can name the columns it measures with the schema.
"""

from jumpgen.results.csvfile import read_csv, write_csv
from jumpgen.results.jsonfile import write_json
from jumpgen.results.outdir import (
    MARKER,
    OutputTarget,
    atomic_dir,
    check_output,
    mark_folder,
    read_marker,
    record_files,
    recover,
    release_all,
    staged_files,
    users_files,
    written_by_jumpgen,
)
from jumpgen.results.schema import (
    BASE_COLUMNS,
    CONFIG_TOML,
    CSV_FILES,
    PLAN_JSON,
    REFERENCES_CSV,
    SIM_CSV,
    SUMMARY_JSON,
    TRAJECTORY_CSV,
    Column,
    ColumnGroup,
    CsvSchema,
)
from jumpgen.results.values import json_ready, number_or_none

__all__ = [
    "BASE_COLUMNS",
    "CONFIG_TOML",
    "CSV_FILES",
    "MARKER",
    "PLAN_JSON",
    "REFERENCES_CSV",
    "SIM_CSV",
    "SUMMARY_JSON",
    "TRAJECTORY_CSV",
    "Column",
    "ColumnGroup",
    "CsvSchema",
    "OutputTarget",
    "atomic_dir",
    "check_output",
    "json_ready",
    "mark_folder",
    "number_or_none",
    "read_csv",
    "read_marker",
    "record_files",
    "recover",
    "release_all",
    "staged_files",
    "users_files",
    "write_csv",
    "write_json",
    "written_by_jumpgen",
]
