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

    def allowed(self, kind: type = float) -> str:
        """Return the accepted values in words, e.g. ``"a number > 0 [N/m]"``.

        Args:
            kind: The type of the field's value (of its items for a tuple field): ``float``,
                ``int``, ``bool`` or ``str``.
        """
        if self.choices is not None:
            return "one of " + ", ".join(repr(c) for c in self.choices)
        if kind is bool:
            return "true or false"
        if kind is str:
            return "a string"
        bounds = [
            f"{op} {v:g}"
            for op, v in ((">", self.gt), (">=", self.ge), ("<", self.lt), ("<=", self.le))
            if v is not None
        ]
        noun = "an integer" if kind is int else "a number"
        what = noun + "".join(" " + b if i == 0 else " and " + b for i, b in enumerate(bounds))
        if self.length is not None:
            plural = "integers" if kind is int else "numbers"
            what = f"a list of {self.length} {plural}" + what.removeprefix(noun)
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
        **bounds: Keyword arguments of `ParamInfo` (gt, ge, lt, le, choices, length). A
            numeric field needs a lower (gt or ge) and an upper (lt or le) bound.

    Returns:
        A `dataclasses.field` carrying a `ParamInfo` in its metadata.

    Raises:
        TypeError: A numeric field lacks a lower or an upper bound, or its default is out of
            its bounds (a programming error in a parameter declaration, raised at import).
    """
    info = ParamInfo(help=help, unit=unit, **bounds)
    values = default if isinstance(default, tuple) else (default,)
    numeric = [v for v in values if isinstance(v, int | float) and not isinstance(v, bool)]
    if numeric:
        if (info.gt is None and info.ge is None) or (info.lt is None and info.le is None):
            raise TypeError(f"numeric parameter {help!r} needs a lower and an upper bound")
        if not all(info.contains(v) for v in numeric):
            raise TypeError(
                f"default {default!r} of {help!r} is not {info.allowed(type(numeric[0]))}"
            )
    return dataclasses.field(default=default, metadata={"param": info})


def info_of(f: dataclasses.Field[Any]) -> ParamInfo:
    """Return the `ParamInfo` of a dataclass field declared with `param`."""
    info = f.metadata.get("param")
    if not isinstance(info, ParamInfo):
        raise TypeError(f"field {f.name} was not declared with jumpgen.config.fields.param")
    return info
