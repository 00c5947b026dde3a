"""The paper's claims (§III, §IV) checked against one method's scenarios, with a verdict each.

Each claim reads only the saved scenario entries of ``summary.json`` (one method's three
scenarios); the thresholds that turn a number into a verdict are this project's reading of the
paper's words and are written next to each claim (docs/results.md lists them).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from jumpgen.report.palette import scenario_label
from jumpgen.results import number_or_none
from jumpgen.vocabulary import Role, ScenarioKey

Scenarios = Mapping[str, Mapping[str, Any]]
"""Scenario key -> its summary entry (one method)."""


class ClaimVerdict(StrEnum):
    """How far one of the paper's claims holds in our numbers."""

    REPRODUCED = "reproduced"
    PARTLY = "partly reproduced"
    NOT_REPRODUCED = "not reproduced"
    NOT_AVAILABLE = "not available"


@dataclass(frozen=True)
class ClaimCheck:
    """One claim measured on one method's scenarios.

    Attributes:
        ours: Our numbers behind the verdict, as a short sentence with units.
        verdict: The verdict.
    """

    ours: str
    verdict: ClaimVerdict


@dataclass(frozen=True)
class ClaimContext:
    """What a claim may need besides the scenarios.

    Attributes:
        knee_target_w: The knee peak every scenario is calibrated to [W].
        knee_tolerance: Relative tolerance of that calibration [-].
        tiptoe_share: Planned share of the jumping motion on the tiptoe [-].
    """

    knee_target_w: float = 400.0
    knee_tolerance: float = 0.02
    tiptoe_share: float = 0.3


@dataclass(frozen=True)
class Claim:
    """One statement of the paper and the rule that checks it.

    Attributes:
        key: Stable identifier.
        paper: The paper's statement (quoted or closely paraphrased).
        rule: How our numbers are turned into a verdict (shown with the table).
        check: The check itself.
    """

    key: str
    paper: str
    rule: str
    check: Callable[[Scenarios, ClaimContext], ClaimCheck]


HEIGHT_RATIO_REPRODUCED = (3.0, 5.0)
"""Arm Swing / No Swing jump-height ratio that counts as "almost four times"."""
TOTAL_REPRODUCED = 0.10
TOTAL_PARTLY = 0.25
"""Relative difference of the leg + trunk output sums (No vs Arm Swing) for "almost no
difference": within 10 % reproduced, within 25 % partly."""
PAPER_ARM_SWING_ORDER: tuple[Role, ...] = (
    Role.KNEE,
    Role.SHOULDER,
    Role.ANKLE,
    Role.ELBOW,
    Role.HIP,
    Role.TRUNK,
)
"""Table II, Arm Swing, in the paper's descending order of output."""
ORDER_PARTLY = 2.0 / 3.0
"""Share of agreeing role pairs (of the 15) for a partly reproduced order."""
TIPTOE_TOLERANCE = 0.05
"""Allowed difference between the tiptoe share and the planned one [-]."""
LEG_ROLES: tuple[Role, ...] = (Role.HIP, Role.KNEE, Role.ANKLE)
ARM_ROLES: tuple[Role, ...] = (Role.SHOULDER, Role.ELBOW)


def _value(scen: Scenarios, key: str, field: str) -> float | None:
    entry = scen.get(key)
    return None if entry is None else number_or_none(entry.get(field))


def _power(scen: Scenarios, key: str, role: Role) -> float | None:
    entry = scen.get(key)
    if entry is None or not isinstance(entry.get("peak_power_w"), Mapping):
        return None
    return number_or_none(entry["peak_power_w"].get(role))


def _sum_power(scen: Scenarios, key: str, roles: Sequence[Role]) -> float | None:
    values = [_power(scen, key, r) for r in roles]
    return None if any(v is None for v in values) else sum(v for v in values if v is not None)


def _unavailable(what: str) -> ClaimCheck:
    return ClaimCheck(f"{what} not in these results", ClaimVerdict.NOT_AVAILABLE)


def check_height_ratio(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """Arm Swing jumps "almost four times" as high as No Swing."""
    arm = _value(scen, ScenarioKey.ARM_SWING, "jump_height_m")
    no = _value(scen, ScenarioKey.NO_SWING, "jump_height_m")
    if arm is None or no is None:
        return _unavailable("Arm Swing or No Swing height")
    if no <= 0.0:
        return ClaimCheck(f"No Swing height {no:.3f} m", ClaimVerdict.NOT_REPRODUCED)
    ratio = arm / no
    ours = f"{arm:.3f} / {no:.3f} m = {ratio:.2f}"
    lo, hi = HEIGHT_RATIO_REPRODUCED
    if lo <= ratio <= hi:
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(ours, ClaimVerdict.PARTLY if ratio > 1.0 else ClaimVerdict.NOT_REPRODUCED)


def check_add_below_no(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """Add Swing jumps lower than No Swing."""
    add = _value(scen, ScenarioKey.ADD_SWING, "jump_height_m")
    no = _value(scen, ScenarioKey.NO_SWING, "jump_height_m")
    if add is None or no is None:
        return _unavailable("Add Swing or No Swing height")
    verdict = ClaimVerdict.REPRODUCED if add < no else ClaimVerdict.NOT_REPRODUCED
    return ClaimCheck(f"Add {add:.3f} m, No {no:.3f} m", verdict)


def check_arm_sinks_deepest(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """Arm Swing sinks deeper than Add Swing and No Swing."""
    depths = {k: _value(scen, k, "sink_depth_m") for k in ScenarioKey}
    if any(d is None for d in depths.values()):
        return _unavailable("a sink depth")
    arm = depths[ScenarioKey.ARM_SWING] or 0.0
    others = [d or 0.0 for k, d in depths.items() if k != ScenarioKey.ARM_SWING]
    deeper = sum(1 for d in others if arm > d)
    ours = ", ".join(f"{_label(k)} {1000.0 * (d or 0.0):.0f} mm" for k, d in depths.items())
    verdict = (ClaimVerdict.NOT_REPRODUCED, ClaimVerdict.PARTLY, ClaimVerdict.REPRODUCED)[deeper]
    return ClaimCheck(ours, verdict)


def check_knee_equal(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """The knee's peak output is the same (≈ 400 W) in the three scenarios."""
    knees = {k: _power(scen, k, Role.KNEE) for k in ScenarioKey}
    if any(v is None for v in knees.values()):
        return _unavailable("a knee peak")
    hits = sum(
        1
        for v in knees.values()
        if v is not None and abs(v - ctx.knee_target_w) <= ctx.knee_tolerance * ctx.knee_target_w
    )
    ours = ", ".join(f"{_label(k)} {v:.0f} W" for k, v in knees.items())
    if hits == len(knees):
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(ours, ClaimVerdict.PARTLY if hits else ClaimVerdict.NOT_REPRODUCED)


def check_knee_largest_in_leg(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """The knee's output is the largest of the leg (hip, knee, ankle) in every scenario."""
    largest: dict[str, Role] = {}
    for key in ScenarioKey:
        powers = {r: _power(scen, key, r) for r in LEG_ROLES}
        if any(v is None for v in powers.values()):
            return _unavailable("a leg peak")
        largest[key] = max(powers, key=lambda r: powers[r] or 0.0)
    hits = sum(1 for r in largest.values() if r == Role.KNEE)
    ours = "largest: " + ", ".join(f"{_label(k)} {r}" for k, r in largest.items())
    if hits == len(largest):
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(ours, ClaimVerdict.PARTLY if hits else ClaimVerdict.NOT_REPRODUCED)


def check_arm_swing_order(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """Arm Swing's outputs in descending order: knee, shoulder, ankle, elbow, hip, trunk."""
    powers = {r: _power(scen, ScenarioKey.ARM_SWING, r) for r in PAPER_ARM_SWING_ORDER}
    if any(v is None for v in powers.values()):
        return _unavailable("an Arm Swing peak")
    ours_order = sorted(powers, key=lambda r: -(powers[r] or 0.0))
    rank = {r: i for i, r in enumerate(ours_order)}
    pairs = [
        (a, b) for i, a in enumerate(PAPER_ARM_SWING_ORDER) for b in PAPER_ARM_SWING_ORDER[i + 1 :]
    ]
    agree = sum(1 for a, b in pairs if rank[a] < rank[b]) / len(pairs)
    ours = " > ".join(str(r) for r in ours_order) + f" ({agree:.0%} of pairs as the paper)"
    if agree == 1.0:
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(
        ours, ClaimVerdict.PARTLY if agree >= ORDER_PARTLY else ClaimVerdict.NOT_REPRODUCED
    )


def check_leg_total_unchanged(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """No Swing and Arm Swing differ little in the summed leg + trunk output."""
    roles = (*LEG_ROLES, Role.TRUNK)
    no = _sum_power(scen, ScenarioKey.NO_SWING, roles)
    arm = _sum_power(scen, ScenarioKey.ARM_SWING, roles)
    if no is None or arm is None or no <= 0.0:
        return _unavailable("a leg or trunk peak")
    rel = (arm - no) / no
    ours = f"No {no:.0f} W, Arm {arm:.0f} W ({rel:+.0%})"
    if abs(rel) <= TOTAL_REPRODUCED:
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(
        ours, ClaimVerdict.PARTLY if abs(rel) <= TOTAL_PARTLY else ClaimVerdict.NOT_REPRODUCED
    )


def check_arm_carries_output(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """The arm's output is large in Arm Swing (the paper: 350 + 200 W against 0 in No Swing)."""
    arm = _sum_power(scen, ScenarioKey.ARM_SWING, ARM_ROLES)
    no = _sum_power(scen, ScenarioKey.NO_SWING, ARM_ROLES)
    legs = _sum_power(scen, ScenarioKey.ARM_SWING, (*LEG_ROLES, Role.TRUNK))
    if arm is None or no is None or legs is None or legs <= 0.0:
        return _unavailable("an arm peak")
    ours = f"Arm Swing {arm:.0f} W ({arm / legs:.0%} of its legs + trunk), No Swing {no:.0f} W"
    # The paper's share: (350 + 200) / (150 + 400 + 300 + 100) = 0.58.
    share = arm / legs
    if share >= 0.29 and no < 0.1 * arm:
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(ours, ClaimVerdict.PARTLY if arm > no else ClaimVerdict.NOT_REPRODUCED)


def check_tiptoe_share(scen: Scenarios, ctx: ClaimContext) -> ClaimCheck:
    """On the tiptoe for the last 30 % of the jumping motion, in every scenario."""
    shares = {k: _value(scen, k, "tiptoe_fraction") for k in ScenarioKey}
    if any(v is None for v in shares.values()):
        return _unavailable("a tiptoe fraction")
    hits = sum(
        1
        for v in shares.values()
        if v is not None and abs(v - ctx.tiptoe_share) <= TIPTOE_TOLERANCE
    )
    ours = ", ".join(f"{_label(k)} {v:.2f}" for k, v in shares.items())
    if hits == len(shares):
        return ClaimCheck(ours, ClaimVerdict.REPRODUCED)
    return ClaimCheck(ours, ClaimVerdict.PARTLY if hits else ClaimVerdict.NOT_REPRODUCED)


def _label(key: str) -> str:
    """The scenario's short name: "No", "Add", "Arm"."""
    return scenario_label(key).split(" ")[0]


CLAIMS: tuple[Claim, ...] = (
    Claim(
        "height_ratio",
        'Arm Swing jumps "almost four times" as high as No Swing',
        "ratio 3–5 reproduced; > 1 partly",
        check_height_ratio,
    ),
    Claim(
        "add_below_no",
        "Add Swing jumps lower than No Swing",
        "Add < No",
        check_add_below_no,
    ),
    Claim(
        "arm_sinks_deepest",
        "Arm Swing sinks deeper than Add Swing and No Swing",
        "deeper than both; than one: partly",
        check_arm_sinks_deepest,
    ),
    Claim(
        "knee_equal",
        "the knee's peak output is the same (≈ 400 W) in the three scenarios",
        "all within the calibration tolerance; some: partly",
        check_knee_equal,
    ),
    Claim(
        "knee_largest_in_leg",
        "the knee's output is the largest in the leg",
        "knee ≥ hip, ankle in all three; in some: partly",
        check_knee_largest_in_leg,
    ),
    Claim(
        "arm_swing_order",
        "Arm Swing, descending: knee, shoulder, ankle, elbow, hip, trunk (Table II)",
        f"same order; ≥ {ORDER_PARTLY:.0%} of role pairs: partly",
        check_arm_swing_order,
    ),
    Claim(
        "leg_total_unchanged",
        "No Swing and Arm Swing: almost no difference in the total of the legs and trunk",
        f"sums within {TOTAL_REPRODUCED:.0%}; {TOTAL_PARTLY:.0%}: partly",
        check_leg_total_unchanged,
    ),
    Claim(
        "arm_carries_output",
        "the arm's output is large in Arm Swing",
        "shoulder + elbow ≥ half the paper's share (0.58) of legs + trunk, No Swing < 10 %",
        check_arm_carries_output,
    ),
    Claim(
        "tiptoe_share",
        "on the tiptoe for the last 30 % of the jumping motion",
        f"every tiptoe fraction within ±{TIPTOE_TOLERANCE:g} of the planned share",
        check_tiptoe_share,
    ),
)
"""The paper's checkable claims, in the order of §III–IV."""


def check_claims(scen: Scenarios, ctx: ClaimContext) -> dict[str, ClaimCheck]:
    """Return every claim's check on one method's scenarios, keyed by `Claim.key`."""
    return {claim.key: claim.check(scen, ctx) for claim in CLAIMS}


def claim_context(summary: Mapping[str, Any]) -> ClaimContext:
    """The context of a saved summary: its knee target, tolerance and tiptoe share."""
    config = summary.get("config") if isinstance(summary.get("config"), Mapping) else {}
    assert isinstance(config, Mapping)
    calibration = config.get("calibration", {})
    tiptoe = config.get("tiptoe", {})
    default = ClaimContext()
    return ClaimContext(
        knee_target_w=number_or_none(summary.get("knee_power_target_w")) or default.knee_target_w,
        knee_tolerance=number_or_none(calibration.get("tolerance")) or default.knee_tolerance,
        tiptoe_share=number_or_none(tiptoe.get("fraction")) or default.tiptoe_share,
    )
