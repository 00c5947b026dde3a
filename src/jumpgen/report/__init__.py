"""Report layer: tables, figures, frames and the HTML page, drawn from a saved results folder.

Nothing here plans or simulates; everything is read from the files described in
docs/results-format.md.
"""

from jumpgen.report.paper_tables import render_tables
from jumpgen.report.write import write_report, write_tables

__all__ = ["render_tables", "write_report", "write_tables"]
