"""Task-space figures: COM, angular momentum, foot posture (Fig. 7), ground forces and ZMP."""

from __future__ import annotations

import mujoco
import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from jumpgen.report.kinematics import com_positions, qpos_rows, site_positions
from jumpgen.report.load import Results, ScenarioData, planned_touchdown_s
from jumpgen.report.palette import scenario_colour, scenario_label
from jumpgen.report.plotting import (
    FONT_SIZE,
    all_spans,
    figure_legend,
    landing_handles,
    mark_landing,
    new_figure,
    phase_handles,
    scenario_handles,
    shade_phases,
)
from jumpgen.results.schema import point_force_column
from jumpgen.vocabulary import Phase

ROW_HEIGHT_IN = 2.2


def _planned_vs_sim(
    ax: Axes,
    s: ScenarioData,
    column: str,
    scale: float = 1.0,
    after: tuple[np.ndarray, np.ndarray] | None = None,
) -> None:
    """One scenario's `column`: planned dashed, simulated solid, phases shaded, landing marked.

    Planned: references.csv's, then `after` ((t, values) of the plan past its end).
    """
    colour = scenario_colour(s.key)
    shade_phases(ax, s.phase_spans)
    ax.plot(s.references["t"], scale * s.references[column], "--", color=colour, linewidth=1.2)
    if after is not None and len(after[0]):
        ax.plot(after[0], scale * after[1], "--", color=colour, linewidth=1.2)
    ax.plot(s.sim["t"], scale * s.sim[column], color=colour, linewidth=1.4)
    mark_landing(ax, s)


def planned_landing_com(model: mujoco.MjModel, s: ScenarioData) -> tuple[np.ndarray, ...]:
    """The plan's own COM (t [s], x, z [m]) after references.csv ends, for a planned landing.

    By forward kinematics of trajectory.csv's poses; empty for a plan without a planned
    landing (its flight's end is not drawn past the references, as before).
    """
    t = np.asarray(s.trajectory["t"])
    past = t > float(s.references["t"][-1]) if len(s.references["t"]) else np.zeros_like(t, bool)
    if planned_touchdown_s(s.plan) is None or not past.any():
        return np.zeros(0), np.zeros(0), np.zeros(0)
    com = com_positions(model, qpos_rows(model, s.trajectory, prefix="")[past])
    return t[past], com[:, 0], com[:, 2]


def _row_title(ax: Axes, s: ScenarioData, what: str) -> None:
    ax.set_title(f"{scenario_label(s.key)}: {what}", fontsize=FONT_SIZE + 1)


def _finish(fig: Figure, axes: list[Axes], ncols: int, title: str, res: Results) -> Figure:
    keys = list(res.scenarios)
    for ax in axes[-ncols:]:
        ax.set_xlabel("time [s]", fontsize=FONT_SIZE)
    fig.suptitle(title, fontsize=FONT_SIZE + 3)
    handles = scenario_handles(keys) + phase_handles(all_spans(res)) + landing_handles(res)
    figure_legend(fig, handles)
    return fig


def com_figure(res: Results, model: mujoco.MjModel) -> Figure:
    """COM height and forward position, planned vs simulated, one row per scenario.

    The plan's COM after its references (the planned landing) from trajectory.csv.
    """
    keys = list(res.scenarios)
    fig, axes = new_figure(len(keys), 2, 10.0, 1.2 + ROW_HEIGHT_IN * len(keys))
    for i, key in enumerate(keys):
        s = res.scenarios[key]
        az, ax_ = axes[2 * i], axes[2 * i + 1]
        t_land, x_land, z_land = planned_landing_com(model, s)
        _planned_vs_sim(az, s, "com_z", after=(t_land, z_land))
        _planned_vs_sim(ax_, s, "com_x", after=(t_land, x_land))
        _row_title(az, s, "COM height")
        _row_title(ax_, s, "COM forward position")
        az.set_ylabel("com_z [m]", fontsize=FONT_SIZE)
        ax_.set_ylabel("com_x [m]", fontsize=FONT_SIZE)
    return _finish(fig, axes, 2, "Centre of mass (planned dashed, simulated solid)", res)


def angular_momentum_figure(res: Results) -> Figure:
    """Centroidal angular momentum about y, planned vs simulated, one row per scenario."""
    keys = list(res.scenarios)
    fig, axes = new_figure(len(keys), 1, 8.0, 1.2 + ROW_HEIGHT_IN * len(keys))
    for ax, key in zip(axes, keys, strict=True):
        s = res.scenarios[key]
        _planned_vs_sim(ax, s, "L_y")
        _row_title(ax, s, "angular momentum")
        ax.set_ylabel("L_y [kg·m²/s]", fontsize=FONT_SIZE)
    return _finish(
        fig,
        axes,
        1,
        "Angular momentum about the COM, pitch axis (planned dashed, simulated solid)",
        res,
    )


def foot_pitch_figure(res: Results) -> Figure:
    """Foot posture of every scenario (paper Fig. 7), tiptoe start of each marked."""
    keys = list(res.scenarios)
    fig, axes = new_figure(1, 1, 8.0, 4.2)
    ax = axes[0]
    for key in keys:
        s = res.scenarios[key]
        colour = scenario_colour(key)
        ax.plot(
            s.references["t"],
            np.degrees(s.references["foot_pitch"]),
            "--",
            color=colour,
            linewidth=1.2,
        )
        ax.plot(s.sim["t"], np.degrees(s.sim["foot_pitch"]), color=colour, linewidth=1.4)
        if Phase.TIPTOE in s.phase_times:
            ax.axvline(s.phase_times[Phase.TIPTOE], color=colour, linestyle=":", linewidth=1.5)
        if s.takeoff_s is not None:
            ax.axvline(s.takeoff_s, color=colour, linestyle="-.", linewidth=1.0)
        mark_landing(ax, s)
    ax.set_xlabel("time [s]", fontsize=FONT_SIZE)
    ax.set_ylabel("foot pitch [deg] (heel up > 0)", fontsize=FONT_SIZE)
    fig.suptitle("Foot posture (planned dashed, simulated solid)", fontsize=FONT_SIZE + 3)
    marks = [
        Line2D([], [], color="black", linestyle=":", label="tiptoe start"),
        Line2D([], [], color="black", linestyle="-.", label="take-off"),
    ]
    figure_legend(fig, scenario_handles(keys) + marks + landing_handles(res), ncol=4)
    return fig


POINT_COLOURS = ("#d62728", "#9467bd", "#2ca02c", "#ff7f0e", "#8c564b", "#e377c2")
"""Line colours of the contact points, in spec order (cycled)."""


def _point_colour(k: int) -> str:
    return POINT_COLOURS[k % len(POINT_COLOURS)]


def _foot_x(res: Results, model: mujoco.MjModel, s: ScenarioData) -> tuple[np.ndarray, ...]:
    """The left foot's tiptoe points' mean x and its raised points' mean x [m]."""
    spec = res.spec
    sites = [pair.left for pair in spec.sites.values()]
    pos = site_positions(model, qpos_rows(model, s.sim), sites)
    stays = np.array([name in spec.tiptoe_points for name in spec.sites])
    return pos[:, stays, 0].mean(axis=1), pos[:, ~stays, 0].mean(axis=1)


def _grf_axes(ax: Axes, s: ScenarioData, points: tuple[str, ...]) -> None:
    shade_phases(ax, s.phase_spans)
    for k, point in enumerate(points):
        column = s.sim[point_force_column(point)]
        ax.plot(s.sim["t"], column, color=_point_colour(k), linewidth=1.4, label=point)
    mark_landing(ax, s)
    ax.set_ylabel("vertical GRF [N]", fontsize=FONT_SIZE)
    _row_title(ax, s, "ground reaction force (both feet)")
    ax.legend(fontsize=FONT_SIZE - 1, loc="upper left")


def _zmp_axes(ax: Axes, s: ScenarioData, toe_x: np.ndarray, heel_x: np.ndarray) -> None:
    shade_phases(ax, s.phase_spans)
    t = s.sim["t"]
    ax.plot(t, toe_x, color=_point_colour(0), linewidth=1.0, linestyle="--", label="tiptoe x")
    ax.plot(t, heel_x, color=_point_colour(1), linewidth=1.0, linestyle="--", label="raised x")
    ax.plot(t, s.sim["zmp_x"], color=scenario_colour(s.key), linewidth=1.4, label="ZMP x")
    mark_landing(ax, s)
    ax.set_ylabel("x [m]", fontsize=FONT_SIZE)
    _row_title(ax, s, "measured ZMP and support")
    ax.legend(fontsize=FONT_SIZE - 1, loc="upper left")


def grf_zmp_figure(res: Results, model: mujoco.MjModel) -> Figure:
    """Each contact point's GRF and the measured ZMP against the foot's x, per scenario.

    The foot's x: of the points that stay down on the tiptoe and of those it raises.
    """
    keys = list(res.scenarios)
    fig, axes = new_figure(len(keys), 2, 10.0, 1.2 + ROW_HEIGHT_IN * len(keys), legend_rows=1)
    for i, key in enumerate(keys):
        s = res.scenarios[key]
        _grf_axes(axes[2 * i], s, tuple(res.spec.sites))
        _zmp_axes(axes[2 * i + 1], s, *_foot_x(res, model, s))
    for ax in axes[-2:]:
        ax.set_xlabel("time [s]", fontsize=FONT_SIZE)
    fig.suptitle(
        "Ground reaction forces and ZMP (left foot sphere positions)", fontsize=FONT_SIZE + 3
    )
    figure_legend(fig, phase_handles(all_spans(res)) + landing_handles(res))
    return fig
