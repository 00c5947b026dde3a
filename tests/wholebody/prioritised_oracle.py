"""Test-only reference oracle: the rate resolution of §II-F (Eqs. 6, 8, 9, 10), prioritised.

The literal, prioritised form of the paper, against which the one-solve KKT form of
`jumpgen.wholebody.kkt` is checked (tests/wholebody/test_solver.py). In the sagittal reduced
coordinates:

Unknowns: the base rates ``[ẋ_0, ż_0, ω_0y]`` (world frame) and the joint rates ``θ̇`` of the
six pitch roles. The primary rows hold, in this order, the toe velocity (x, z) (Eq. 5), the
centroidal angular momentum L_y (Eq. 4) and the COM velocity (x, z) (Eq. 7), each written as
``J_base @ base_rates + J_theta @ θ̇``. The secondary rows (Eqs. 9-10) are arm joint rates and
the foot pitch rate, resolved in the null space of the COM task; what redundancy is left is
resolved by the minimum norm of θ̇, as the paper does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: Number of pitch roles (shoulder, elbow, trunk, hip, knee, ankle).
N_ROLES = 6
#: Tikhonov term of the null-space solve; keeps it defined when a secondary task is redundant.
_NULL_SPACE_REG = 1e-10


@dataclass(frozen=True)
class RateSolution:
    """Result of one resolution step.

    Attributes:
        base_rates: ``[ẋ_0, ż_0, ω_0y]`` of the base link, world frame [m/s, m/s, rad/s].
        theta_dot: Pitch-role joint rates [rad/s], shape (6,).
        sigma_min: Smallest singular value of the COM Jacobian J_G of Eq. 8 [m/rad].
        damping: Damping λ² added to ``J_G J_Gᵀ`` in this step [m²/rad²].
    """

    base_rates: np.ndarray
    theta_dot: np.ndarray
    sigma_min: float
    damping: float


def eliminate_base(
    J_base: np.ndarray, J_theta: np.ndarray, b_contact: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Eq. 6: base rates from the toe and angular-momentum rows, ``base = J' θ̇ + V' b``.

    Args:
        J_base: Rows (toe x, toe z, L_y) against the base rates, shape (3, 3).
        J_theta: The same rows against θ̇, shape (3, 6).
        b_contact: Targets ``[ṗ_toe_x, ṗ_toe_z, L_y]`` [m/s, m/s, kg·m²/s].

    Returns:
        ``(J', V'b)``: shape (3, 6) and (3,).
    """
    sol = np.linalg.solve(J_base, np.column_stack((J_theta, b_contact)))
    return -sol[:, :N_ROLES], sol[:, N_ROLES]


def damped_pinv_rows2(
    J: np.ndarray, sigma_eps: float, lam_max: float
) -> tuple[np.ndarray, float, float]:
    """Damped pseudo-inverse of a 2-row matrix with damping that grows near a singularity.

    Damping ``λ² = lam_max² (1 - (σ_min/ε)²)`` when ``σ_min < ε``, else 0 (Nakamura-Hanafusa).

    Returns:
        ``(J⁺, σ_min, λ²)``.
    """
    G = J @ J.T
    a, b, d = G[0, 0], G[0, 1], G[1, 1]
    half_tr = 0.5 * (a + d)
    disc = np.sqrt(max(0.25 * (a - d) ** 2 + b * b, 0.0))
    sigma_min = float(np.sqrt(max(half_tr - disc, 0.0)))
    lam2 = 0.0 if sigma_min >= sigma_eps else lam_max**2 * (1.0 - (sigma_min / sigma_eps) ** 2)
    a, d = a + lam2, d + lam2
    det = a * d - b * b
    G_inv = np.array([[d, -b], [-b, a]]) / det
    return J.T @ G_inv, sigma_min, lam2


def solve_rates(
    J_base: np.ndarray,
    J_theta: np.ndarray,
    b_primary: np.ndarray,
    S_secondary: np.ndarray,
    b_secondary: np.ndarray,
    sigma_eps: float = 0.05,
    lam_max: float = 0.05,
) -> RateSolution:
    """Resolve one step: Eqs. 6 and 8, with the secondary tasks of Eqs. 9-10 in the null space.

    Args:
        J_base: Primary rows (toe x, toe z, L_y, COM x, COM z) against the base rates, (5, 3).
        J_theta: The same rows against θ̇, (5, 6).
        b_primary: Their targets, (5,).
        S_secondary: Secondary rows, each against ``[base_rates, θ̇]`` (k, 9); k may be 0.
        b_secondary: Their targets, (k,).
        sigma_eps: Singular value of J_G below which damping starts [m/rad].
        lam_max: Damping at a full singularity [m/rad].

    Returns:
        The base and joint rates with the conditioning of the step.
    """
    Jp, Vb = eliminate_base(J_base[:3], J_theta[:3], b_primary[:3])
    J_G = J_theta[3:] + J_base[3:] @ Jp
    rhs = b_primary[3:] - J_base[3:] @ Vb
    J_G_pinv, sigma_min, lam2 = damped_pinv_rows2(J_G, sigma_eps, lam_max)
    theta_dot = J_G_pinv @ rhs
    if S_secondary.shape[0]:
        J2 = S_secondary[:, 3:] + S_secondary[:, :3] @ Jp
        r2 = b_secondary - S_secondary[:, :3] @ Vb - J2 @ theta_dot
        J2N = J2 - (J2 @ J_G_pinv) @ J_G  # J2 (I - J_G⁺ J_G)
        G2 = J2N @ J2N.T
        G2[np.diag_indices_from(G2)] += _NULL_SPACE_REG
        theta_dot = theta_dot + J2N.T @ np.linalg.solve(G2, r2)
    return RateSolution(Jp @ theta_dot + Vb, theta_dot, sigma_min, lam2)
