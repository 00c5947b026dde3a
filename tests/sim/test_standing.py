"""A robot standing still under constant references: drift, forces, ZMP."""

from __future__ import annotations

import mujoco
import numpy as np

from jumpgen.robot import Robot
from jumpgen.robot.freejoint import pin_to_mj_qpos
from jumpgen.sim import SimResult, SimStatus

G = 9.81


def test_standing_stays_put(standing: SimResult) -> None:
    tb = standing.table
    assert standing.status is SimStatus.NO_FLIGHT
    assert tb["t"][-1] >= 1.0
    drift = np.hypot(tb["com_x"] - tb["com_x"][0], tb["com_z"] - tb["com_z"][0])
    assert drift.max() < 0.005


def test_sphere_forces_carry_the_weight(standing: SimResult, robot: Robot) -> None:
    tb = standing.table
    spheres = sum(tb[f"grf:{s}_z"] for s in ("l_toe", "r_toe", "l_heel", "r_heel"))
    np.testing.assert_allclose(spheres, tb["grf_toe_z"] + tb["grf_heel_z"], rtol=1e-12)
    # Newton: standing still, the floor carries the weight (independent of the contact code).
    weight = robot.mass_kg * G
    assert abs(float(np.mean(spheres)) - weight) < 0.005 * weight
    assert np.all(np.abs(spheres - weight) < 0.03 * weight)
    # Every sphere carries load and the sides share it.
    for side in ("toe", "heel"):
        left, right = tb[f"grf:l_{side}_z"], tb[f"grf:r_{side}_z"]
        assert left.min() > 10.0
        np.testing.assert_allclose(left, right, rtol=0.02)


def test_standing_zmp_between_heel_and_toe(standing: SimResult) -> None:
    tb = standing.table
    zmp = tb["zmp_x"]
    assert np.isfinite(zmp).all()
    assert np.all(zmp > tb["pos:l_heel_x"]) and np.all(zmp < tb["pos:l_toe_x"])
    # Moment balance about the COM column: ZMP near the COM ground projection when still.
    assert np.max(np.abs(zmp - tb["com_x"])) < 0.02
    assert standing.metrics.zmp_in_support
    assert standing.metrics.tiptoe_fraction == 0.0


def test_foot_contacts_have_the_documented_mixed_solref(robot: Robot) -> None:
    """docs/simulation.md: sphere solref 0.01 and floor 0.02 mix to (0.015, 1) at every contact."""
    m = robot.mj_model
    d = mujoco.MjData(m)
    d.qpos[:] = pin_to_mj_qpos(robot.stance_q(0.0, -0.3))
    d.qpos[2] -= 0.0005  # 0.5 mm into the floor: all four spheres touch
    mujoco.mj_forward(m, d)
    assert d.ncon == 4
    spheres = {s.geom_id for s in robot.foot.points}
    for c in d.contact[: d.ncon]:
        assert {int(c.geom1), int(c.geom2)} & spheres
        np.testing.assert_allclose(c.solref, [0.015, 1.0], rtol=1e-12)
