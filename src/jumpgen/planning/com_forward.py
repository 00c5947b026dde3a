"""Forward (x) COM motion onto the toe before the tiptoe phase (§II-B)."""

from __future__ import annotations

from jumpgen.config.params import TiptoeParams
from jumpgen.planning.body import PlanningBody
from jumpgen.planning.quintic import QuinticSegment, rest_to_rest


def com_forward(body: PlanningBody, tiptoe: TiptoeParams, t_end: float) -> QuinticSegment:
    """Quintic COM x from standing to ``toe_x + tiptoe.com_offset_m``, rest to rest.

    Runs from t = 0 to ``t_end`` and is held afterwards (`Trajectory` clamping): ``t_end`` is
    the end of the preparatory shift, or the tiptoe start when there is no shift phase.

    Args:
        body: Standing COM and toe positions [m].
        tiptoe: Forward COM target offset relative to the toe [m].
        t_end: End of the forward motion [s], > 0.

    Returns:
        The COM x trajectory [m].
    """
    target = body.toe_x_m + tiptoe.com_offset_m
    return rest_to_rest(0.0, t_end, body.com_x_m, target)
