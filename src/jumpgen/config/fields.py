"""Field metadata for configuration dataclasses: unit, help text and validation bounds.

Every configuration parameter is a field of a frozen dataclass declared with `param`, so the
TOML dump (`jumpgen config`), the loader and the validation are generic over all sections.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class ParamInfo:
    """What a configuration field means and which values it accepts.

    Attributes:
        help: One-line description (shown as a comment by `jumpgen config`).
        unit: Physical unit, e.g. ``"N/m"``; ``"-"`` for dimensionless.
        gt: Exclusive lower bound, if any.
        ge: Inclusive lower bound, if any.
        lt: Exclusive upper bound, if any.
        le: Inclusive upper bound, if any.
        choices: The allowed values of a string field, if restricted.
        length: The required length of a tuple field, if fixed.
    """

    help: str
    unit: str = "-"
    gt: float | None = None
    ge: float | None = None
    lt: float | None = None
    le: float | None = None
    choices: tuple[str, ...] | None = None
    length: int | None = None

    def allowed(self) -> str:
        """Return the accepted range in words, e.g. ``"a number > 0 [N/m]"``."""
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        bounds = [
            f"{op} {v:g}"
            for op, v in ((">", self.gt), (">=", self.ge), ("<", self.lt), ("<=", self.le))
            if v is not None
        ]
        what = "a number" if not bounds else "a number " + " and ".join(bounds)
        if self.length is not None:
            what = f"a list of {self.length} numbers" + what.removeprefix("a number")
        return what + (f" [{self.unit}]" if self.unit != "-" else "")

    def contains(self, value: float) -> bool:
        """Return whether a scalar value lies within the bounds."""
        return not (
            (self.gt is not None and not value > self.gt)
            or (self.ge is not None and not value >= self.ge)
            or (self.lt is not None and not value < self.lt)
            or (self.le is not None and not value <= self.le)
        )


def param(default: Any, help: str, unit: str = "-", **bounds: Any) -> Any:
    """Declare a configuration field with its default, unit, help and bounds.

    Args:
        default: Default value (immutable: float, int, str, bool or tuple).
        help: One-line description.
        unit: Physical unit.
        **bounds: Keyword arguments of `ParamInfo` (gt, ge, lt, le, choices, length).

    Returns:
        A `dataclasses.field` carrying a `ParamInfo` in its metadata.
    """
    info = ParamInfo(help=help, unit=unit, **bounds)
    return dataclasses.field(default=default, metadata={"param": info})


def info_of(f: dataclasses.Field[Any]) -> ParamInfo:
    """Return the `ParamInfo` of a dataclass field declared with `param`."""
    info = f.metadata.get("param")
    if not isinstance(info, ParamInfo):
        raise TypeError(f"field {f.name} was not declared with jumpgen.config.fields.param")
    return info
