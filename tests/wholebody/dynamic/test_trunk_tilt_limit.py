"""The trunk tilt's row in the dynamic QP: the simulation's tilt, its rate and its braking bound."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from jumpgen.config import JumpgenConfig
from jumpgen.robot import Robot
from jumpgen.robot.trunk import trunk_frame_id, trunk_tilts_rad
from jumpgen.wholebody.dynamic.setup import build_setup
from jumpgen.wholebody.dynamic.terms import DynamicModel


def test_the_row_reads_the_trunk_tilt_and_keeps_it_able_to_brake(robot: Robot) -> None:
    cfg = JumpgenConfig()
    setup = build_setup(robot, cfg, np.full(len(robot.point_frame_ids), 1.0))
    tilt = setup.tilt
    assert tilt.frame == trunk_frame_id(robot)
    assert tilt.limit_rad == cfg.sim.fall_tilt_rad - cfg.dynamic.tilt_margin_rad
    model = robot.pin_model
    q = setup.q0.copy()
    q[3:7] = pin.Quaternion(pin.exp3(np.array([0.05, 0.8, 0.02]))).coeffs()  # leaning forward
    rng = np.random.default_rng(5)
    v, a = rng.normal(size=model.nv), rng.normal(size=model.nv)
    terms = DynamicModel(robot).evaluate(q, v, ())
    theta = tilt.tilt_rad(terms)
    assert theta == pytest.approx(float(trunk_tilts_rad(robot, q[None])[0]), abs=1e-12)
    # the rate u·ω is the tilt's time derivative (central difference along v)
    eps = 1e-6
    ahead, back = (pin.integrate(model, q, s * eps * v) for s in (1.0, -1.0))
    numeric = float(np.diff(trunk_tilts_rad(robot, np.array([back, ahead])))[0]) / (2 * eps)
    u = tilt.axis(terms)
    omega = terms.frame_velocity(tilt.frame)[3:]
    assert float(u @ omega) == pytest.approx(numeric, rel=1e-6, abs=1e-8)
    # the row against q̈ plus its drift is u · the link's angular acceleration (Pinocchio)
    c = tilt.compute_qp_inequalities(terms)
    data = model.createData()
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    acc = pin.getFrameClassicalAcceleration(model, data, tilt.frame, pin.LOCAL_WORLD_ALIGNED)
    drift = float(u @ terms.frame_drift(tilt.frame)[3:])
    assert c.G.shape == (1, terms.layout.n_x)
    assert float(c.G[0, terms.layout.acc] @ a) + drift == pytest.approx(
        float(u @ acc.angular), abs=1e-9
    )
    # met with equality, the next step's rate is the speed that still stops at the bound
    dt = 1.0 / cfg.wholebody.rate_hz
    rate_next = float(u @ omega) + (float(c.h[0]) + drift) * dt
    b = cfg.dynamic.tilt_braking_rad_s2
    theta_next = theta + rate_next * dt
    assert rate_next == pytest.approx(tilt.speed_bound_rad_s(theta), abs=1e-9)
    assert rate_next**2 <= 2.0 * b * (tilt.limit_rad - theta_next) + 1e-9
    assert tilt.speed_bound_rad_s(tilt.limit_rad + 0.1) == 0.0  # beyond the bound: stop
