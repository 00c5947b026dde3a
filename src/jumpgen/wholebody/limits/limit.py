"""The `Limit` base class and its `Constraint` ``G x ≤ h`` (mink's ``Limit`` / ``Constraint``).

A limit says whether an unconstrained step already respects it (`Limit.is_satisfied`, the fast
path taken at nearly every step) and, when not, gives its linear inequalities over the step's
variables (`Limit.compute_qp_inequalities`): ``G x ≤ h``, today with ``x = ṡ`` (9 columns,
`jumpgen.wholebody.layout`). `KKTSolver` stacks the constraints of every limit and hands the
step to a QP solver. A bound on one role rate is two rows (`Constraint.rate_bounds`); a limit
that couples several variables (a joint torque, a contact force) writes its rows the same way.
"""

from __future__ import annotations

import abc
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from jumpgen.wholebody.kinematics import SagittalKinematics
from jumpgen.wholebody.layout import N_STATE


@dataclass(frozen=True)
class Constraint:
    """Linear inequalities ``G x ≤ h`` over the step's variables.

    Attributes:
        G: Rows against the variables (today ṡ), (m, n_x).
        h: Their upper bounds, (m,) in each row's unit (a bound of ``+inf`` never binds).
    """

    G: np.ndarray
    h: np.ndarray

    @classmethod
    def rate_bounds(
        cls, columns: Sequence[int], lower: np.ndarray, upper: np.ndarray, n_x: int = N_STATE
    ) -> Constraint:
        """``lower ≤ x[columns] ≤ upper`` as rows ``x_j ≤ upper_j``, then ``-x_j ≤ -lower_j``.

        Args:
            columns: The bounded variables (e.g. the role columns of ṡ).
            lower: Their lower bounds, (len(columns),).
            upper: Their upper bounds, (len(columns),).
            n_x: Number of variables.
        """
        n = len(columns)
        G = np.zeros((2 * n, n_x))
        G[np.arange(n), columns] = 1.0
        G[np.arange(n, 2 * n), columns] = -1.0
        return cls(G, np.concatenate((upper, -np.asarray(lower))))

    @classmethod
    def stack(cls, constraints: Sequence[Constraint]) -> Constraint:
        """All rows of ``constraints``, in order (at least one constraint)."""
        if len(constraints) == 1:
            return constraints[0]
        return cls(
            np.vstack([c.G for c in constraints]), np.concatenate([c.h for c in constraints])
        )


class Limit(abc.ABC):
    """Linear inequalities on the variables of one step."""

    @abc.abstractmethod
    def is_satisfied(self, kin: SagittalKinematics, rates: list[float]) -> bool:
        """Whether the step rates ``rates`` (ṡ as floats, (9,)) respect the limit."""

    @abc.abstractmethod
    def compute_qp_inequalities(self, kin: SagittalKinematics) -> Constraint:
        """The limit's rows ``G ṡ ≤ h`` at ``kin.state``."""
