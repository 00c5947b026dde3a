"""Deprecated name of `jumpgen.sim.measured_columns` (kept until `sim/run.py` imports that)."""

from jumpgen.sim.measured_columns import build_table, zmp_x

__all__ = ["build_table", "zmp_x"]
