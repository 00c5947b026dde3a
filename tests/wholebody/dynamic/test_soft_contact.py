"""MuJoCo's soft contact law in the dynamic plan (`SoftContactAcceleration`, issue 24).

The law's numbers are checked against MuJoCo's own constraint rows: at a state with every
contact sphere in the floor (three depths: inside the impedance's ramp, past its width, and
a light touch) and a random velocity, ``mj_forward`` gives per pyramid edge ``efc_KBIP``,
``efc_R``, ``efc_D``, ``efc_aref``; the plan's rows (the code the stepper runs, on Pinocchio's
terms of the same state) must give the same numbers to 1e-9: the normal law's ``a_ref`` is the
mean of the four edges' and its ``R_n`` a quarter of the edges' common ``R``; the tangential
law's reference is the edges' half difference over μ.
"""

from __future__ import annotations

import dataclasses

import mujoco
import numpy as np
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.robot.freejoint import pin_to_mj_qpos, pin_to_mj_qvel
from jumpgen.wholebody.dynamic.constraints.soft_contact import SoftContactAcceleration
from jumpgen.wholebody.dynamic.setup import contact_rows
from jumpgen.wholebody.dynamic.terms import DynamicModel

TOL = 1e-9


def soft_config() -> JumpgenConfig:
    """The defaults with ``dynamic.contact_model = "soft"``."""
    base = JumpgenConfig()
    return dataclasses.replace(
        base, dynamic=dataclasses.replace(base.dynamic, contact_model="soft")
    )


@pytest.mark.parametrize("depth_m", [0.0004, 0.0015, 0.00005])
def test_law_matches_mujoco_rows(any_robot: Robot, depth_m: float) -> None:
    robot = any_robot
    rows = contact_rows(robot, soft_config())
    assert isinstance(rows, SoftContactAcceleration)
    q = robot.stance_q(0.0, 0.0)
    q[2] -= depth_m
    v = np.random.default_rng(7).normal(0.0, 0.05, robot.pin_model.nv)
    m, d = robot.mj_model, mujoco.MjData(robot.mj_model)
    d.qpos[:], d.qvel[:] = pin_to_mj_qpos(q), pin_to_mj_qvel(q, v)
    mujoco.mj_forward(m, d)
    closed = tuple(range(len(robot.foot.points)))
    terms = DynamicModel(robot).evaluate(q, v, closed)
    eq = rows.compute_equalities(terms)
    lay = terms.layout
    assert d.ncon >= len(closed)
    for i, point in enumerate(robot.foot.points):
        (c,) = [
            c for c in range(d.ncon) if point.geom_id in (d.contact[c].geom1, d.contact[c].geom2)
        ]
        edges = np.flatnonzero(d.efc_id == c)
        assert len(edges) == 4
        assert np.all(d.efc_type[edges] == mujoco.mjtConstraint.mjCNSTR_CONTACT_PYRAMIDAL)
        par, dist = rows.parameters[i], rows.distance(terms, i)
        assert dist == pytest.approx(d.efc_pos[edges[0]], abs=TOL)
        imp, imp_p = par.impedance(dist)
        kbip = np.array([par.stiffness, par.damping, imp, imp_p])
        np.testing.assert_allclose(d.efc_KBIP[edges], np.tile(kbip, (4, 1)), rtol=TOL, atol=TOL)
        np.testing.assert_allclose(d.efc_R[edges], par.row_regularisers(dist), rtol=TOL)
        np.testing.assert_allclose(d.efc_D[edges], 1.0 / par.row_regularisers(dist), rtol=TOL)
        force = lay.force(i)
        # normal law: the edges' mean reference, a quarter of their R
        assert eq.b[3 * i + 2] == pytest.approx(np.mean(d.efc_aref[edges]), abs=TOL)
        assert eq.A[3 * i + 2, force.start + 2] == pytest.approx(d.efc_R[edges[0]] / 4, rel=TOL)
        # tangential law along MuJoCo's tangents t1, t2: (aref_+ − aref_−) / (2 μ)
        frame = d.contact[c].frame.reshape(3, 3)
        mu = d.contact[c].friction[0]
        for k, t in enumerate(frame[1:]):
            ref = (d.efc_aref[edges[2 * k]] - d.efc_aref[edges[2 * k + 1]]) / (2 * mu)
            assert t @ np.append(eq.b[3 * i : 3 * i + 2], 0.0) == pytest.approx(ref, abs=TOL)
        r_t = eq.A[3 * i, force.start]
        assert r_t == pytest.approx(d.efc_R[edges[0]] / (2 * mu * mu), rel=TOL)
        assert eq.A[3 * i + 1, force.start + 1] == r_t
