"""`AccelerationTask`: weighted rows ``J x ≈ commanded`` of the dynamic step (pink's task shape).

A task is built with its cost (the weight of its squared residual in the QP) and its gain (a
natural frequency ω of a critically damped PD on its tracking error, ``k_p = ω²``,
``k_d = 2ω``, or a first-order gain); `set_target` gives it its reference at every step,
`compute_jacobian` its rows against the unknowns ``x = [q̈, f]`` and `compute_error` the task
error and the commanded value of ``J x`` (reference acceleration plus feedback minus the drift
``J̇ q̇``).
"""

from __future__ import annotations

import abc
from typing import ClassVar, NamedTuple

import numpy as np

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.dynamic.terms import StepTerms


class AccelerationError(NamedTuple):
    """A task's error and what its rows should equal at one step (a named tuple, ten a step).

    Attributes:
        error: Task value minus its reference, (dim,) in the task's units.
        commanded: The commanded ``J x``, (dim,).
    """

    error: np.ndarray
    commanded: np.ndarray


class AccelerationTask(abc.ABC):
    """Rows of the dynamic step's least-squares cost.

    Args:
        cost: Weight of the task's squared residual ``‖J x − commanded‖²`` (> 0).
        frequency_rad_s: Natural frequency ω of the PD on the error [rad/s] (``k_p = ω²``,
            ``k_d = 2ω``); a first-order task reads it as its gain [1/s].

    Attributes:
        name: The task's name (the key of its recorded error).
        cost: The cost of the current step: as given, or its share (`set_share`).
        full_cost: As given.
        kp: Position gain [1/s²].
        kd: Velocity gain [1/s].
    """

    name: ClassVar[str]

    def __init__(self, cost: float, frequency_rad_s: float) -> None:
        if not cost > 0.0:
            raise WholeBodyError(f"dynamic task {self.name}: cost must be > 0, got {cost}")
        self.cost = cost
        self.full_cost = cost
        self.frequency_rad_s = frequency_rad_s
        self.kp, self.kd = frequency_rad_s**2, 2.0 * frequency_rad_s

    def set_share(self, share: float) -> None:
        """The step's cost as the share ``share`` [-] (clipped to [0, 1]) of the full cost.

        A task ramped in (the planned landing's posture and base pitch,
        `jumpgen.wholebody.dynamic.landing.posture_ramp`).
        """
        self.cost = self.full_cost * min(max(share, 0.0), 1.0)

    @abc.abstractmethod
    def compute_jacobian(self, terms: StepTerms) -> np.ndarray:
        """The task's rows against ``x``, (dim, n_x)."""

    @abc.abstractmethod
    def compute_error(self, terms: StepTerms) -> AccelerationError:
        """The error at the current target and the commanded ``J x``."""


def acceleration_rows(terms: StepTerms, rows: np.ndarray) -> np.ndarray:
    """``rows`` against q̈ (dim, nv) placed into the unknowns ``x`` (zero force columns)."""
    out = np.zeros((len(rows), terms.layout.n_x))
    out[:, terms.layout.acc] = rows
    return out
