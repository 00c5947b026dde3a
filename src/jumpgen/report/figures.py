"""The list of report figures and writing them as PNG files."""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from functools import partial
from pathlib import Path

import mujoco
from matplotlib.figure import Figure

from jumpgen.report.fig_joints import comparison_joint_figure, scenario_joint_figure
from jumpgen.report.fig_motion import (
    angular_momentum_figure,
    com_figure,
    foot_pitch_figure,
    grf_zmp_figure,
)
from jumpgen.report.fig_power import bars_figure, power_figure
from jumpgen.report.load import Results
from jumpgen.report.palette import scenario_label
from jumpgen.report.plotting import save
from jumpgen.vocabulary import ScenarioKey

logger = logging.getLogger(__name__)

Progress = Callable[[str], None]
COMPARISONS: tuple[tuple[str, str], ...] = (
    (ScenarioKey.ARM_SWING, ScenarioKey.NO_SWING),
    (ScenarioKey.ARM_SWING, ScenarioKey.ADD_SWING),
)


@dataclass(frozen=True)
class FigureSpec:
    """One figure of the report.

    Attributes:
        name: File stem, e.g. ``com`` for ``figures/com.png``.
        caption: What the figure shows, in words.
        build: Draws the figure.
    """

    name: str
    caption: str
    build: Callable[[], Figure]


@dataclass(frozen=True)
class WrittenFigure:
    """A figure written to disk: its path and caption."""

    path: Path
    caption: str


def _joint_specs(res: Results) -> list[FigureSpec]:
    specs = [
        FigureSpec(
            f"joints_{k}",
            f"Joint angles of the six pitch roles, {scenario_label(k)} (paper Figs. 3-5).",
            partial(scenario_joint_figure, res, k),
        )
        for k in res.scenarios
    ]
    for a, b in COMPARISONS:
        if a in res.scenarios and b in res.scenarios:
            specs.append(
                FigureSpec(
                    f"joints_{a}_vs_{b}",
                    f"Joint angles, {scenario_label(a)} vs {scenario_label(b)} (paper Fig. 6).",
                    partial(comparison_joint_figure, res, a, b),
                )
            )
    return specs


def figure_specs(res: Results, model: mujoco.MjModel) -> list[FigureSpec]:
    """Return every figure the results allow, in report order."""
    return [
        *_joint_specs(res),
        FigureSpec(
            "com",
            "COM height and forward position, planned vs simulated (the planned landing from "
            "the plan's poses; touchdown and standstill or fall marked).",
            lambda: com_figure(res, model),
        ),
        FigureSpec(
            "angular_momentum",
            "Centroidal angular momentum L_y, planned vs simulated.",
            lambda: angular_momentum_figure(res),
        ),
        FigureSpec(
            "foot_pitch",
            "Foot posture of the scenarios, tiptoe start marked (paper Fig. 7).",
            lambda: foot_pitch_figure(res),
        ),
        FigureSpec(
            "grf_zmp",
            "Ground reaction force of each contact point; measured ZMP against the foot's "
            "tiptoe and raised points.",
            lambda: grf_zmp_figure(res, model),
        ),
        FigureSpec(
            "power",
            "Joint power |τ·q̇| per pitch role with the ground-phase peaks (Table II).",
            lambda: power_figure(res),
        ),
        FigureSpec(
            "summary_bars",
            "Jump height and peak knee power per scenario.",
            lambda: bars_figure(res),
        ),
    ]


def write_figures(
    res: Results, model: mujoco.MjModel, out_dir: Path, progress: Progress | None = None
) -> list[WrittenFigure]:
    """Draw every figure into ``out_dir/<name>.png``.

    Args:
        res: The loaded results.
        model: The robot's MuJoCo model (for foot positions).
        out_dir: The figures folder (created).
        progress: Called with a short message before each figure.
    """
    out = []
    for spec in figure_specs(res, model):
        if progress is not None:
            progress(f"figure {spec.name}")
        path = save(spec.build(), out_dir / f"{spec.name}.png")
        logger.debug("wrote %s", path)
        out.append(WrittenFigure(path, spec.caption))
    return out
