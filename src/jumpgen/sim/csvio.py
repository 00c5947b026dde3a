"""Writing and reading `sim.csv` (one header row, one row per sample)."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import numpy.typing as npt

from jumpgen.errors import ResultsError

FloatArray = npt.NDArray[np.float64]


def write_sim_csv(path: str | Path, table: Mapping[str, FloatArray]) -> Path:
    """Write the table as CSV with a header row; NaN is written as ``nan``.

    Returns:
        The path written.
    """
    path = Path(path)
    names = list(table)
    data = np.column_stack([np.asarray(table[k], dtype=float) for k in names])
    np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.9g")
    return path


def read_sim_csv(path: str | Path) -> dict[str, FloatArray]:
    """Read a table written by `write_sim_csv`.

    Raises:
        ResultsError: The file is missing or malformed.
    """
    path = Path(path)
    try:
        with path.open() as fh:
            names = fh.readline().strip().split(",")
            data = np.loadtxt(fh, delimiter=",", ndmin=2)
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{path}: cannot read sim table: {exc}") from None
    if data.shape[1] != len(names):
        raise ResultsError(f"{path}: {len(names)} header names but {data.shape[1]} columns")
    return {name: data[:, k].copy() for k, name in enumerate(names)}
