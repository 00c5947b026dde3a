"""A planned landing retimed to the measured touchdown (`RetimedLanding`), against closed forms."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from jumpgen.sim.com_landing import ComLanding
from jumpgen.sim.planned_landing import RetimedLanding

OMEGA = 6.0


@dataclass(frozen=True)
class Sampled:
    pos: np.ndarray
    vel: np.ndarray
    acc: np.ndarray


@dataclass(frozen=True)
class Plan:
    """A planned landing: the COM's spring-damper from the planned touchdown, L_y decaying."""

    drop: ComLanding
    posture_end: np.ndarray

    @property
    def t_touchdown_s(self) -> float:
        return self.drop.t0_s

    def com(self, ts: np.ndarray) -> Sampled:
        rows = [self.drop.at(float(t)) for t in ts]
        return Sampled(*(np.array([r[i] for r in rows]) for i in range(3)))

    def momentum(self, ts: np.ndarray) -> Sampled:
        tau = np.maximum(ts - self.t_touchdown_s, 0.0)
        return Sampled(np.exp(-tau), -np.exp(-tau), np.exp(-tau))

    def posture(self, ts: np.ndarray) -> Sampled:
        n = len(ts)
        return Sampled(
            *(
                np.tile(v, (n, 1))
                for v in (self.posture_end, 0 * self.posture_end, 0 * self.posture_end)
            )
        )


@pytest.fixture
def plan() -> Plan:
    drop = ComLanding(
        2.20, np.array([0.05, 0.95]), np.array([0.0, -2.0]), np.array([0.04, 0.92]), 8.0
    )
    return Plan(drop, np.array([0.1, -0.2]))


def test_it_starts_at_the_measured_state_and_ends_over_the_measured_feet(plan: Plan) -> None:
    com, vel, rest = np.array([0.08, 0.93]), np.array([0.1, -2.2]), np.array([0.06, 0.92])
    r = RetimedLanding.at_touchdown(plan, 2.186, com, vel, rest, OMEGA)
    pos0, vel0, _ = r.com(2.186)
    assert np.allclose(pos0, com) and np.allclose(vel0, vel)
    pos_end, vel_end, acc_end = r.com(2.186 + 20.0)
    assert np.allclose(pos_end, rest, atol=1e-9) and np.allclose(vel_end, 0.0, atol=1e-9)
    assert np.allclose(acc_end, 0.0, atol=1e-9)


def test_the_plan_is_retimed_to_the_measured_touchdown(plan: Plan) -> None:
    r = RetimedLanding.at_touchdown(plan, 2.186, np.zeros(2), np.zeros(2), np.zeros(2), OMEGA)
    assert r.shift_s == pytest.approx(2.186 - 2.20)
    L, rate = r.momentum(2.186 + 0.1)  # 0.1 s after the touchdown: the plan's 0.1 s
    assert pytest.approx(np.exp(-0.1)) == L and rate == pytest.approx(-np.exp(-0.1))
    # the correction is the spring-damper of the touchdown offset: in between both move
    planned = plan.com(np.array([2.20 + 0.1]))
    pos, _, _ = r.com(2.186 + 0.1)
    dp, _, _ = r.correction.at(2.186 + 0.1)
    assert np.allclose(pos, planned.pos[0] + dp)
    assert np.allclose(r.posture(3.0)[0], plan.posture_end)
