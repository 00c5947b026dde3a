"""Deprecated: `sim.csv` is written and read by `jumpgen.results` (`write_csv`, `read_csv`).

Kept only while ``jumpgen.sim`` re-exports these two names (tests use them); both delegate to
the one CSV writer and reader of `jumpgen.results.csvfile`.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import numpy.typing as npt

from jumpgen.results.csvfile import read_csv, write_csv
from jumpgen.results.schema import SIM_CSV

FloatArray = npt.NDArray[np.float64]


def write_sim_csv(path: str | Path, table: Mapping[str, FloatArray]) -> Path:
    """Write `table` as sim.csv (`jumpgen.results.write_csv` with `SIM_CSV`)."""
    return write_csv(Path(path), SIM_CSV, table)


def read_sim_csv(path: str | Path) -> dict[str, FloatArray]:
    """Read a sim.csv (`jumpgen.results.read_csv`).

    Raises:
        ResultsError: The file is missing or malformed.
    """
    return read_csv(Path(path), text_columns=SIM_CSV.text_columns)
