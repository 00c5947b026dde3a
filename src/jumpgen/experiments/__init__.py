"""Experiments layer (library functions only): scenarios end to end, calibration, `reproduce`.

Results are written into a given folder through `jumpgen.results`; the commands, the
progress display and the report live in `jumpgen.cli` and `jumpgen.report`.
"""
