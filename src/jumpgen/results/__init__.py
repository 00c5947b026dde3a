"""Results on disk shared by the experiments and report layers: the output-folder rule."""

from jumpgen.results.outdir import (
    MARKER,
    OutputTarget,
    atomic_dir,
    check_output,
    recover,
    written_by_jumpgen,
)

__all__ = ["MARKER", "OutputTarget", "atomic_dir", "check_output", "recover", "written_by_jumpgen"]
