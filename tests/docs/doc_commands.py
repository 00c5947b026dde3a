"""The shell commands written in README.md and docs/*.md, extracted so that tests run them.

A command is either a line of an indented block that starts with ``jumpgen`` or ``make``
(its ``# comment`` dropped), or an inline code span that starts with ``jumpgen `` (wrapped
lines joined). Each is one of three kinds:

* ``name``: a bare ``jumpgen <sub-command>`` naming a command in prose (``jumpgen plan``);
  the sub-command must exist.
* ``synopsis``: a command with placeholders (an upper-case metavariable such as ``DIR`` or
  ``MODEL.urdf``, a ``path/to/`` path, ``...`` or ``a|b``); the sub-command and every option
  it names must exist.
  Optional parts in brackets with no placeholder are not placeholders: the command runs
  without them (``[--no-report]``), and must parse with them.
* ``run``: everything else, run as written (in a sandbox) by `tests/docs/test_doc_commands.py`.
"""

from __future__ import annotations

import re
import shlex
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
DOCS = (ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")))

_BLOCK_LINE = re.compile(r"^ {4}((?:jumpgen|make)\b.*)$", flags=re.M)
_SPAN = re.compile(r"`(jumpgen [^`]+)`")
_FENCE = re.compile(r"^```.*?^```", flags=re.M | re.S)
METAVAR = re.compile(r"^[A-Z][A-Z0-9_]*(\.[a-z]+)?(/)?$")
_BRACKET = re.compile(r"\s*\[[^\[\]]*\]")


@dataclass(frozen=True)
class DocCommand:
    """One shell command written in a doc.

    Attributes:
        doc: The file, relative to the repository root.
        line: Its line number (1-based).
        text: The command as written, whitespace collapsed, brackets kept.
        kind: ``run``, ``synopsis`` or ``name`` (see the module docstring).
    """

    doc: str
    line: int
    text: str
    kind: str

    @property
    def id(self) -> str:
        """A test id: ``README.md:48``."""
        return f"{self.doc}:{self.line}"

    @property
    def runnable(self) -> str:
        """The command with its optional ``[...]`` parts removed."""
        return " ".join(_BRACKET.sub("", self.text).split())

    @property
    def with_options(self) -> str:
        """The command with its optional parts' brackets dropped (all options given)."""
        return " ".join(self.text.replace("[", " ").replace("]", " ").split())

    def words(self) -> list[str]:
        """The runnable command split as the shell splits it (up to a redirection)."""
        words = shlex.split(self.runnable)
        return words[: words.index(">")] if ">" in words else words


def _kind(text: str) -> str:
    words = text.split()
    if words[0] == "jumpgen" and len(words) == 2 and not words[1].startswith("-"):
        return "name"
    if words[0] == "jumpgen" and words[1] == "robot" and len(words) == 3:
        return "name"
    tokens = text.replace("[", " ").replace("]", " ").split()
    if "..." in tokens or any("|" in t for t in tokens):
        return "synopsis"
    if any(METAVAR.match(t) or t.startswith("path/to/") for t in tokens[1:]):
        return "synopsis"
    return "run"


def _line_of(text: str, offset: int) -> int:
    return text.count("\n", 0, offset) + 1


def extract(path: Path) -> list[DocCommand]:
    """Every command written in the markdown file `path`, in the order written."""
    text = path.read_text(encoding="utf-8")
    doc = str(path.relative_to(ROOT))
    masked = _FENCE.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)
    found: list[tuple[int, str]] = []
    for m in _BLOCK_LINE.finditer(masked):
        command = m.group(1).split(" #", 1)[0].strip()
        found.append((m.start(1), command))
    for m in _SPAN.finditer(masked):
        found.append((m.start(1), " ".join(m.group(1).split())))
    found.sort()
    return [DocCommand(doc, _line_of(text, at), cmd, _kind(cmd)) for at, cmd in found]


def all_commands() -> list[DocCommand]:
    """The commands of README.md and of every docs/*.md file."""
    return [c for path in DOCS for c in extract(path)]
