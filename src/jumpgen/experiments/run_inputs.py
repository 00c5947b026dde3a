"""Which configuration keys a run reads: the inputs that decide its result.

`traced_config` returns a copy of a configuration whose sections record every field read
from them (``section.field``, the dotted keys of ``jumpgen config``). A run is deterministic,
so its result depends only on the values it read; and which fields it reads next depends only
on the values read so far. Hence two configurations that agree on every key one run of the
first read give the same run: `same_inputs` is that test, and `jumpgen sweep` uses it to
compute each distinct run once (`jumpgen.experiments.sweep`). Nothing here is a hand list of
which scenario uses which key: the run itself says what it read.

A read is recorded however it happens (attribute access, a generated ``__eq__``/``__hash__``,
``dataclasses.asdict``, `jumpgen.config.config_to_dict`), except the copy of the fields that
``dataclasses.replace`` makes into its new object: that copy is traced in turn, so what is read
from it later is recorded there. A section that is pickled or copied (to another process, for
example) counts as read whole, since what happens to the copy is not seen.
"""

from __future__ import annotations

import dataclasses
import json
import sys
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

from jumpgen.config import JumpgenConfig

_REPLACE_FRAMES = ("replace", "_replace", "__replace__")


class InputTrace:
    """The keys read from a traced configuration while the trace is on."""

    def __init__(self) -> None:
        self.keys: set[str] = set()
        self.active = True

    @contextmanager
    def paused(self) -> Iterator[None]:
        """Reads inside the block are not recorded (writing files, for example)."""
        before, self.active = self.active, False
        try:
            yield
        finally:
            self.active = before


def _traced_class(cls: type, section: str, trace: InputTrace) -> type:
    names = frozenset(f.name for f in dataclasses.fields(cls))

    def __getattribute__(self: Any, name: str) -> Any:  # noqa: N807
        if trace.active:
            if name in names:
                frame = sys._getframe(1)
                by_replace = (
                    frame.f_code.co_name in _REPLACE_FRAMES
                    and frame.f_globals.get("__name__") == "dataclasses"
                )
                if not by_replace:
                    trace.keys.add(f"{section}.{name}")
            elif name == "__dict__":  # every field at once
                trace.keys.update(f"{section}.{n}" for n in names)
        return object.__getattribute__(self, name)

    def __reduce_ex__(self: Any, protocol: Any) -> Any:  # noqa: N807
        # a copy or another process: what it reads is not seen, so all of it counts
        values = {n: object.__getattribute__(self, n) for n in names}
        if trace.active:
            trace.keys.update(f"{section}.{n}" for n in names)
        return (_rebuild, (cls, values))

    return type(
        cls.__name__,
        (cls,),
        {
            "__getattribute__": __getattribute__,
            "__reduce_ex__": __reduce_ex__,
            "__reduce__": lambda self: __reduce_ex__(self, 2),
            "__module__": cls.__module__,
            "__qualname__": cls.__qualname__,
        },
    )


def _rebuild(cls: type, values: Mapping[str, Any]) -> Any:
    return cls(**values)


def traced_config(cfg: JumpgenConfig) -> tuple[JumpgenConfig, InputTrace]:
    """A copy of `cfg` whose sections record the keys read from them, and the trace."""
    trace = InputTrace()
    sections = {}
    for sec in dataclasses.fields(cfg):
        obj = getattr(cfg, sec.name)
        cls = _traced_class(type(obj), sec.name, trace)
        sections[sec.name] = cls(**{f.name: getattr(obj, f.name) for f in dataclasses.fields(obj)})
    return JumpgenConfig(**sections), trace


def input_values(config: Mapping[str, Mapping[str, Any]], keys: set[str]) -> dict[str, Any]:
    """``{key: value}`` of `keys` in a nested configuration dict, sorted by key (a copy)."""
    out = {}
    for key in sorted(keys):
        section, _, name = key.partition(".")
        out[key] = json.loads(json.dumps(config[section][name]))
    return out


def _canonical(value: Any) -> str:
    return json.dumps(value, sort_keys=True)


def same_inputs(config: Mapping[str, Mapping[str, Any]], inputs: Mapping[str, Any]) -> bool:
    """Whether a nested configuration dict holds every value of `inputs` (a run's reads)."""
    for key, value in inputs.items():
        section, _, name = key.partition(".")
        try:
            here = config[section][name]
        except KeyError:
            return False
        if _canonical(here) != _canonical(value):
            return False
    return True
