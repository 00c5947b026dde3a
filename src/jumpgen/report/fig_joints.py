"""Joint-angle figures (paper Figs. 3-6): the six pitch roles, planned dashed, simulated solid."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from jumpgen.report.load import Results
from jumpgen.report.palette import ROLE_LABELS, scenario_colour, scenario_label
from jumpgen.report.plotting import (
    FONT_SIZE,
    all_spans,
    figure_legend,
    lacking_role_panel,
    landing_handles,
    mark_landing,
    new_figure,
    phase_handles,
    scenario_handles,
    shade_phases,
)
from jumpgen.results.schema import joint_columns


def role_joint(res: Results, role: str) -> str:
    """Return the left-side joint of a pitch role (from the robot spec)."""
    return res.spec.roles[role].left


def joint_figure(res: Results, keys: list[str], title: str) -> Figure:
    """Return the 2 x 3 grid of role angles of the given scenarios.

    The phases of the first scenario are shaded.

    Args:
        res: The loaded results.
        keys: Scenarios to draw (present in ``res``).
        title: Figure title.
    """
    fig, axes = new_figure(2, 3, 10.0, 5.6)
    for ax, (role, label) in zip(axes, ROLE_LABELS.items(), strict=True):
        if role not in res.spec.roles:
            lacking_role_panel(ax, label)
            continue
        joint = role_joint(res, role)
        shade_phases(ax, res.scenarios[keys[0]].phase_spans)
        for key in keys:
            s = res.scenarios[key]
            colour = scenario_colour(key)
            ax.plot(
                s.trajectory["t"],
                np.degrees(s.trajectory[joint]),
                "--",
                color=colour,
                linewidth=1.2,
            )
            ax.plot(
                s.sim["t"], np.degrees(s.sim[joint_columns(joint)[0]]), color=colour, linewidth=1.4
            )
            mark_landing(ax, s)
        ax.set_title(f"{label} ({joint})", fontsize=FONT_SIZE + 1)
        ax.set_ylabel("angle [deg]", fontsize=FONT_SIZE)
    for ax in axes[3:]:
        ax.set_xlabel("time [s]", fontsize=FONT_SIZE)
    fig.suptitle(title, fontsize=FONT_SIZE + 3)
    handles = scenario_handles(keys) + phase_handles(all_spans(res)) + landing_handles(res)
    figure_legend(fig, handles)
    return fig


def scenario_joint_figure(res: Results, key: str) -> Figure:
    """Return the joint-angle figure of one scenario."""
    return joint_figure(
        res, [key], f"Joint angles, {scenario_label(key)} (planned dashed, simulated solid)"
    )


def comparison_joint_figure(res: Results, first: str, second: str) -> Figure:
    """Return the joint-angle comparison of two scenarios (phases of ``first`` shaded)."""
    title = (
        f"Joint angles, {scenario_label(first)} vs {scenario_label(second)} "
        f"(phases of {scenario_label(first)} shaded)"
    )
    return joint_figure(res, [first, second], title)
