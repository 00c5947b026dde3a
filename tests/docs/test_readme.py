"""The README's Python example runs as written, and its set-up commands are the Makefile's."""

from __future__ import annotations

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_readme_python_example_runs() -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```python\n(.*?)```", text, flags=re.S)
    assert blocks, "README has no python example"
    namespace: dict[str, object] = {}
    exec(compile(blocks[0], "README.md", "exec"), namespace)
    result = namespace["result"]
    # the paper's uncalibrated Arm Swing jumps whole, and the default controlled landing does
    # not hold it: it drifts 0.52 m after the touchdown and its base pitches 0.60 rad off
    assert result.reached_apex  # type: ignore[attr-defined]
    assert result.status == "fell", result.reason  # type: ignore[attr-defined]
    assert result.reason.startswith("base pitch")  # type: ignore[attr-defined]
    assert result.landing.com_drift_m > 0.3  # type: ignore[attr-defined]


def test_readme_commands_exist_in_makefile() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    make = (ROOT / "Makefile").read_text(encoding="utf-8")
    for target in ("run", "test"):
        assert f"    make {target}\n" in readme
        assert re.search(rf"^{target}:", make, flags=re.M)
    assert "make test" in (ROOT / ".ci" / "run").read_text(encoding="utf-8")
