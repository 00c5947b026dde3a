"""Bad foot models: contact points a spec names in ``[sites]`` or ``[contacts]``.

Each `Case` runs the real `jumpgen` command in a sandbox (the harness: `badinput`) and must
exit 2 after one line naming the bad input, with every file of the sandbox as it was. A spec
may name any number of contact points per foot, each saying whether it stays on the floor on
the tiptoe (``on_tiptoe``; toe and heel default to true and false); the tiptoe must keep at
least one point down and raise at least one.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from badinput import Case, check_case, g1_edit, spec_edit

INFO = "robot info --robot my/robot.toml"
G1_INFO = "robot info --robot g1/robot.toml"
TOE = 'toe = { left = "left_toe", right = "right_toe" }'
HEEL = 'heel = { left = "left_heel", right = "right_heel" }'
G1_TOE = 'toe = { left = "left_ankle_roll_link", right = "right_ankle_roll_link", point_m = [0.12'
G1_HEEL = "heel = { left = "

CASES = [
    Case(
        "sites-point-without-on-tiptoe",
        INFO,
        "missing sites.front.on_tiptoe: say whether the point stays on the floor on the "
        "tiptoe (true) or is raised (false)",
        spec_edit(TOE, TOE.replace("toe =", "front =")),
    ),
    Case(
        "sites-on-tiptoe-not-a-bool",
        INFO,
        "sites.toe.on_tiptoe = 'yes' must be true or false",
        spec_edit(TOE, TOE.replace(" }", ', on_tiptoe = "yes" }')),
    ),
    Case(
        "sites-every-point-stays",
        INFO,
        "[sites]: every point has on_tiptoe = true; the tiptoe keeps at least one point of "
        "each foot on the floor (true) and raises at least one (false)",
        spec_edit(HEEL, HEEL.replace(" }", ", on_tiptoe = true }")),
    ),
    Case(
        "sites-no-point-stays",
        INFO,
        "[sites]: none has on_tiptoe = true",
        spec_edit(TOE, TOE.replace(" }", ", on_tiptoe = false }")),
    ),
    Case(
        "sites-unknown-point-key",
        INFO,
        "unknown key sites.toe.ontiptoe; known: left, right, on_tiptoe",
        spec_edit(TOE, TOE.replace(" }", ", ontiptoe = true }")),
    ),
    Case(
        "sites-point-name-not-an-identifier",
        INFO,
        "sites point name 'toe-1' must be a letter then letters, digits or _",
        spec_edit(TOE, TOE.replace("toe =", '"toe-1" =').replace(" }", ", on_tiptoe = true }")),
    ),
    Case(
        "sites-point-not-a-table",
        INFO,
        'sites.toe must be a table { left = "...", right = "...", on_tiptoe = true }',
        spec_edit(TOE, 'toe = "left_toe"'),
    ),
    Case(
        "sites-one-site-for-two-points",
        INFO,
        "sites.ball.left names site 'left_toe', already sites.toe.left",
        spec_edit(
            TOE, TOE + "\n" + TOE.replace("toe =", "ball =").replace(" }", ", on_tiptoe = true }")
        ),
    ),
    Case(
        "sites-empty",
        INFO,
        "[sites] names no contact point",
        spec_edit(TOE + "\n" + HEEL + "\n", ""),
    ),
    Case(
        "sites-point-names-a-missing-site",
        INFO,
        "sites.ball.left names site 'left_ball', which the MJCF does not have",
        spec_edit(
            TOE,
            TOE + '\nball = { left = "left_ball", right = "right_ball", on_tiptoe = true }',
        ),
    ),
    Case(
        "contacts-point-without-on-tiptoe",
        G1_INFO,
        "missing contacts.front.on_tiptoe",
        g1_edit(G1_TOE, G1_TOE.replace("toe =", "front =")),
    ),
    Case(
        "contacts-on-tiptoe-not-a-bool",
        G1_INFO,
        "contacts.heel.on_tiptoe = 0 must be true or false",
        g1_edit(G1_HEEL, "heel = { on_tiptoe = 0, left = "),
    ),
    Case(
        "contacts-every-point-raised",
        G1_INFO,
        "[contacts]: none has on_tiptoe = true",
        g1_edit(G1_TOE, G1_TOE.replace("toe = {", "toe = { on_tiptoe = false,")),
    ),
]


@pytest.mark.parametrize("case", CASES, ids=[c.name for c in CASES])
def test_bad_foot_input(case: Case, sandbox: Path, capsys: pytest.CaptureFixture[str]) -> None:
    check_case(case, sandbox, capsys)
