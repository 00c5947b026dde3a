"""The floating-base rows of the equation of motion ``M q̈ + h = Sᵀ τ + Σ J_fᵀ f``.

The base is not actuated: its six rows ``M_b q̈ − J_f,bᵀ f = −h_b`` must hold exactly; the
joint rows then give the torques (`StepTerms.torques`).
"""

from __future__ import annotations

import numpy as np

from jumpgen.robot.model import BASE_NV
from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.dynamic.terms import StepTerms


class FloatingBaseDynamics:
    """``M[:6] q̈ − J_f[:, :6]ᵀ f = −h[:6]`` (Newton-Euler of the whole body)."""

    def compute_equalities(self, terms: StepTerms) -> Equality:
        """The six base rows at ``terms``."""
        lay = terms.layout
        A = np.zeros((BASE_NV, lay.n_x))
        A[:, lay.acc] = terms.M[:BASE_NV]
        A[:, lay.forces] = -terms.force_jacobian[:, :BASE_NV].T
        return Equality(A, -terms.h[:BASE_NV])
