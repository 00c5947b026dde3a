"""The `Limit` base class: bounds on the pitch-role rates of one step (mink's ``Limit`` shape).

A limit says whether an unbounded step already respects it (`is_satisfied`, the fast path
taken at nearly every step) and, when not, gives its bounds on the six role rates
(`compute_qp_inequalities`); `KKTSolver` intersects the bounds of all limits and solves the
bounded problem. Limits that are not a box on the role rates (joint torques, contact forces:
``G ṡ ≤ h``) need a general inequality container and a QP in place of the box-bounded
least squares of `KKTSolver.solve_bounded`; the solver takes its limits as a list, so they
are added the same way.
"""

from __future__ import annotations

import abc
from dataclasses import dataclass

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics


@dataclass(frozen=True)
class RateBounds:
    """Box bounds on the six pitch-role rates ``ṡ[JOINT_PART]``.

    Attributes:
        lower: Lower bounds [rad/s], (6,).
        upper: Upper bounds [rad/s], (6,).
    """

    lower: np.ndarray
    upper: np.ndarray


class Limit(abc.ABC):
    """Bounds on the role rates of one step."""

    @abc.abstractmethod
    def is_satisfied(self, kin: SagittalKinematics, rates: list[float]) -> bool:
        """Whether the step rates ``rates`` (ṡ as floats, (9,)) respect the limit."""

    @abc.abstractmethod
    def compute_qp_inequalities(self, kin: SagittalKinematics) -> RateBounds:
        """The limit's bounds on the role rates at ``kin.state``."""
