"""MuJoCo's soft contact law on a closed point: ``J q̈ = a_ref − R f`` instead of ``J q̈ = 0``.

MuJoCo does not hold a contact rigid: on every active row of a contact its constraint solution
satisfies ``J q̈ = a_ref − R f`` (docs "Computation → Soft constraints"), with the reference
acceleration ``a_ref = −B (J v) − K d(r) r`` of the row's distance ``r`` (the penetration is
``r < 0``; ``r`` is ``efc_pos − efc_margin``), the stiffness ``K = 1 / (d_max² τ² ζ²)`` and
damping ``B = 2 / (d_max τ)`` from the mixed ``solref = (τ, ζ)`` (direct ``(−k, −b)``:
``K = k / d_max²``, ``B = b / d_max``), the impedance ``d(r)`` of ``solimp`` and the
regulariser ``R = (1 − d) / d · diagApprox``, ``diagApprox`` from the bodies'
``body_invweight0`` (engine_core_constraint.c: ``getsolparam``, ``getimpedance``,
``mj_makeImpedance``, ``mj_diagApprox``; the pair's parameters mixed as MuJoCo 4.2 mixes
them: ``geom_priority``, ``option/solmix``, ``option/fricmix``).

A sphere on the floor with ``condim = 3`` and MuJoCo's default pyramidal cone has four edge
rows ``J_e = J_n ± μ J_t``, force ``f_n = Σ λ_e``, one regulariser ``R_py = 2 μ² R_0`` with
``R_0 = (1 − d)/d · (1 + μ²) · tran``. Where every edge carries force (``|f_t| ≤ μ f_n / 2``
per tangent, `ContactParameters.law_friction`) the four rows sum to the normal law
``J_n q̈ = −B J_n v − K d r − (R_py / 4) f_n`` and their differences to the tangential one
``J_t q̈ = −B J_t v − R_py / (2 μ²) f_t`` (no spring: a loaded soft contact creeps). Both are
linear in the step's unknowns ``[q̈, f]``, so the plan carries the same compliance:
`SoftContactAcceleration` replaces the three rigid rows of each closed point by the normal
law, its distance ``r`` from the plan's own state (sphere centre height − radius − floor
height), and the tangential law at MuJoCo's contact point (``radius + r / 2`` below the
centre). MuJoCo leaves ``J̇ v`` out of the contact rows; so does the law.

The normal law alone with rigid horizontal rows is not consistent: two points of one rigid
foot keep their distance (``d·(J_toe − J_heel) = 0``), so one combination of the rows has no
``q̈`` left and would fix the toe-heel force difference (the QP is then infeasible); with the
tangential law that combination sets the foot's internal (squeeze) force, as in MuJoCo.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import mujoco
import numpy as np

from jumpgen.errors import WholeBodyError
from jumpgen.wholebody.dynamic.constraints.equality import Equality
from jumpgen.wholebody.dynamic.terms import StepTerms

#: A closed point above the floor by more than this (beyond the margin) carries no force, as
#: MuJoCo generates no contact there; the tolerance absorbs the stance's rounding [m].
OPEN_TOLERANCE_M = 1e-9
#: MuJoCo's mjMINVAL, mjMINIMP and mjMAXIMP (engine_core_constraint.c).
MJ_MINVAL, MJ_MINIMP, MJ_MAXIMP = 1e-15, 0.0001, 0.9999


@dataclass(frozen=True)
class ContactParameters:
    """One sphere-floor pair's contact parameters as MuJoCo mixes and clamps them.

    Attributes:
        solref: ``(τ [s], ζ)`` (standard) or ``(−k, −b)`` (direct), after the 2-timestep clamp.
        solimp: ``(d_0, d_width, width [m], midpoint, power)``, clamped as MuJoCo does.
        friction: The pair's friction ``(μ_1, μ_2)`` of the two tangent directions.
        condim: The pair's contact dimension (1, 3, 4 or 6).
        pyramidal: Whether the cone is pyramidal (else elliptic).
        impratio: ``opt.impratio``.
        margin_m: ``efc_margin`` (the pair's margin − gap) [m].
        tran_inv_kg: ``diagApprox``'s translational part, ``body_invweight0`` of the sphere's
            body plus the floor's [1/kg].
        floor_height_m: Height of the floor plane [m].
    """

    solref: tuple[float, float]
    solimp: tuple[float, float, float, float, float]
    friction: tuple[float, float]
    condim: int
    pyramidal: bool
    impratio: float
    margin_m: float
    tran_inv_kg: float
    floor_height_m: float

    @cached_property
    def stiffness(self) -> float:
        """``K`` of ``a_ref`` (efc_KBIP[0]) [1/s²]."""
        tau, zeta = self.solref
        d_w = self.solimp[1]
        if tau > 0:
            return 1.0 / max(MJ_MINVAL, d_w * d_w * tau * tau * zeta * zeta)
        return -tau / max(MJ_MINVAL, d_w * d_w)

    @cached_property
    def damping(self) -> float:
        """``B`` of ``a_ref`` (efc_KBIP[1]) [1/s]."""
        tau, zeta = self.solref
        d_w = self.solimp[1]
        if zeta > 0:
            return 2.0 / max(MJ_MINVAL, d_w * tau)
        return -zeta / max(MJ_MINVAL, d_w)

    def impedance(self, dist_m: float) -> tuple[float, float]:
        """``(d, ∂d/∂r)`` at the distance ``dist_m`` (efc_KBIP[2:4]; ``getimpedance``)."""
        d0, dw, width, mid, power = self.solimp
        if d0 == dw or width <= MJ_MINVAL:
            return 0.5 * (d0 + dw), 0.0
        x = (dist_m - self.margin_m) / width
        sgn = 1.0 if x >= 0 else -1.0
        x = abs(x)
        if x >= 1 or x <= 0:
            return (dw if x >= 1 else d0), 0.0
        if power == 1:
            y, y_p = x, 1.0
        elif x <= mid:
            a = 1.0 / mid ** (power - 1)
            y, y_p = a * x**power, power * a * x ** (power - 1)
        else:
            b = 1.0 / (1 - mid) ** (power - 1)
            y, y_p = 1 - b * (1 - x) ** power, power * b * (1 - x) ** (power - 1)
        return d0 + y * (dw - d0), y_p * sgn * (dw - d0) / width

    def row_regularisers(self, dist_m: float, imp: float | None = None) -> np.ndarray:
        """``efc_R`` of the pair's constraint rows at ``dist_m`` (MuJoCo's row order).

        Args:
            dist_m: The distance [m].
            imp: ``d`` at ``dist_m`` when already known (`impedance`).
        """
        if imp is None:
            imp, _ = self.impedance(dist_m)
        factor = (1.0 - imp) / imp
        tran = self.tran_inv_kg
        if self.condim == 1:
            return np.array([max(MJ_MINVAL, factor * tran)])
        if self.condim != 3:
            raise WholeBodyError(f"soft contact: condim {self.condim} is not supported (1 or 3)")
        mu0, mu1 = self.friction
        if not self.pyramidal:  # elliptic: normal, then tangents with R[1] = R[0] / impratio
            r0 = max(MJ_MINVAL, factor * tran)
            r1 = r0 / max(MJ_MINVAL, self.impratio)
            return np.array([r0, r1, r1 * mu0 * mu0 / (mu1 * mu1)])
        r0 = max(MJ_MINVAL, factor * (tran + mu0 * mu0 * tran))
        mu = mu0 * np.sqrt(1.0 / max(MJ_MINVAL, self.impratio))
        return np.full(4, 2.0 * mu * mu * r0)

    @cached_property
    def _pyramid_constants(self) -> tuple[float, float] | None:
        """``((1 + μ²) tran, 2 μ_r²)`` of `row_regularisers`' pyramidal rows, or None.

        ``μ_r = μ / √impratio``; None unless the cone is pyramidal with condim 3.
        """
        if self.condim != 3 or not self.pyramidal:
            return None
        mu0, tran = self.friction[0], self.tran_inv_kg
        mu = mu0 * math.sqrt(1.0 / max(MJ_MINVAL, self.impratio))
        return tran + mu0 * mu0 * tran, 2.0 * mu * mu

    def law_regularisers(self, dist_m: float, imp: float) -> tuple[float, float]:
        """``(R_n, R_t)`` of the laws [1/kg]: `normal_from_rows`, `tangential_from_rows`.

        The same floating-point operations as reading `row_regularisers`, without its array.

        Args:
            dist_m: The distance [m].
            imp: ``d`` at ``dist_m`` (`impedance`).
        """
        constants = self._pyramid_constants
        if constants is None:
            rows = self.row_regularisers(dist_m, imp)
            return self.normal_from_rows(rows), self.tangential_from_rows(rows)
        mu0, mu1 = self.friction
        if mu0 != mu1:
            raise WholeBodyError("soft contact: anisotropic friction is not supported")
        row = constants[1] * max(MJ_MINVAL, (1.0 - imp) / imp * constants[0])
        return row / 4.0, row / (2.0 * mu0 * mu0)

    def normal_regulariser(self, dist_m: float) -> float:
        """``R_n`` of the normal law ``J_n q̈ = a_ref − R_n f_n`` [1/kg]."""
        return self.normal_from_rows(self.row_regularisers(dist_m))

    def normal_from_rows(self, rows: np.ndarray) -> float:
        """``R_n`` from the rows' ``efc_R`` (`row_regularisers`) [1/kg]."""
        return float(rows[0] if self.condim == 1 or not self.pyramidal else rows[0] / 4.0)

    def law_friction(self) -> float:
        """The largest ``|f_t| / f_n`` per tangent direction at which the law holds.

        Pyramidal: each edge force ``λ = f_n / (2 (condim − 1)) ± f_t / (2 μ)`` must stay
        ≥ 0, so ``|f_t| ≤ μ f_n / (condim − 1)`` (μ / 2 for condim 3: beyond it an edge
        lets go and the contact slides); elliptic: μ.
        """
        mu = self.friction[0]
        return mu / (self.condim - 1) if self.pyramidal and self.condim > 1 else mu

    def tangential_regulariser(self, dist_m: float) -> float:
        """``R_t`` of the tangential law ``J_t q̈ = −B J_t v − R_t f_t`` (both tangents) [1/kg]."""
        return self.tangential_from_rows(self.row_regularisers(dist_m))

    def tangential_from_rows(self, rows: np.ndarray) -> float:
        """``R_t`` from the rows' ``efc_R`` (`row_regularisers`) [1/kg]."""
        if self.condim == 1:
            raise WholeBodyError("soft contact: a frictionless contact has no tangential law")
        mu0, mu1 = self.friction
        if mu0 != mu1:
            raise WholeBodyError("soft contact: anisotropic friction is not supported")
        return float(rows[0] / (2.0 * mu0 * mu0) if self.pyramidal else rows[1])

    def static_distance(self, force_n: float) -> float:
        """The distance at rest under the normal force ``force_n``: ``K d(r) r = −R_n(r) f``.

        Solved by bisection on ``[−0.1 m, margin]`` (the left side falls monotonically) [m].
        """

        def residual(r: float) -> float:
            imp, _ = self.impedance(r)
            return self.stiffness * imp * (r - self.margin_m) + self.normal_regulariser(r) * force_n

        lo, hi = self.margin_m - 0.1, self.margin_m
        for _ in range(200):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if residual(mid) < 0 else (lo, mid)
        return 0.5 * (lo + hi)

    def reference(
        self, dist_m: float, normal_velocity_m_s: float, imp: float | None = None
    ) -> float:
        """``a_ref = −B v_n − K d (r − margin)`` of the normal row [m/s²].

        Args:
            dist_m: The distance [m].
            normal_velocity_m_s: The normal row's velocity ``J_n q̇`` [m/s].
            imp: ``d`` at ``dist_m`` when already known (`impedance`).
        """
        if imp is None:
            imp, _ = self.impedance(dist_m)
        return -self.damping * normal_velocity_m_s - self.stiffness * imp * (dist_m - self.margin_m)


def _floor_geoms(model: mujoco.MjModel) -> list[int]:
    return [
        g
        for g in range(model.ngeom)
        if model.geom_bodyid[g] == 0
        and model.geom_type[g] == mujoco.mjtGeom.mjGEOM_PLANE
        and (model.geom_contype[g] or model.geom_conaffinity[g])
    ]


def _mix(model: mujoco.MjModel, g1: int, g2: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, int]:
    """solref, solimp, friction (3) and condim of a geom pair (MuJoCo 4.2's contact parameters).

    The higher ``geom_priority`` wins; at equal priority ``opt.solmix`` ``average`` (the
    element-wise mean of standard solrefs, the minimum where one is direct; the mean of
    solimp), friction by ``opt.fricmix`` (max, geometric, min), condim the larger.

    Raises:
        WholeBodyError: ``opt.solmix`` is ``series`` (not carried by the plan).
    """
    p1, p2 = int(model.geom_priority[g1]), int(model.geom_priority[g2])
    if p1 != p2:
        hi = g1 if p1 > p2 else g2
        return (
            np.array(model.geom_solref[hi]),
            np.array(model.geom_solimp[hi]),
            np.array(model.geom_friction[hi]),
            int(model.geom_condim[hi]),
        )
    if model.opt.solmix != mujoco.mjtSolMix.mjSOLMIX_AVERAGE:
        raise WholeBodyError("soft contact: only option/solmix = average is carried by the plan")
    ref1, ref2 = model.geom_solref[g1], model.geom_solref[g2]
    standard = ref1[0] > 0 and ref2[0] > 0
    solref = 0.5 * (ref1 + ref2) if standard else np.minimum(ref1, ref2)
    solimp = 0.5 * (model.geom_solimp[g1] + model.geom_solimp[g2])
    fr1, fr2 = model.geom_friction[g1], model.geom_friction[g2]
    if model.opt.fricmix == mujoco.mjtFricMix.mjFRICMIX_GEOMETRIC:
        friction = np.sqrt(fr1 * fr2)
    elif model.opt.fricmix == mujoco.mjtFricMix.mjFRICMIX_MIN:
        friction = np.minimum(fr1, fr2)
    else:
        friction = np.maximum(fr1, fr2)
    return solref, solimp, friction, max(int(model.geom_condim[g1]), int(model.geom_condim[g2]))


def contact_parameters(
    model: mujoco.MjModel, sphere_geom: int, timestep_s: float
) -> ContactParameters:
    """The parameters of ``sphere_geom`` on the model's floor plane, as MuJoCo applies them.

    Args:
        model: The robot's MuJoCo model (the verification's).
        sphere_geom: The contact sphere's geom id.
        timestep_s: The simulation's timestep (the verification sets its own) [s].

    ``opt.o_solref``/``o_solimp``/``o_margin`` replace the geoms' only with the override flag
    enabled (as in MuJoCo); ``solref[0]`` is raised to two timesteps unless refsafe is disabled.

    Raises:
        WholeBodyError: The model has no floor plane, or the floor is not horizontal.
    """
    floors = _floor_geoms(model)
    if not floors:
        raise WholeBodyError("soft contact: the MuJoCo model has no floor plane")
    floor = floors[0]
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, model.geom_quat[floor])
    if rot[8] < 1.0 - 1e-12:
        raise WholeBodyError("soft contact: the floor plane is not horizontal")
    solref, solimp, friction, condim = _mix(model, sphere_geom, floor)
    margin = max(float(model.geom_margin[sphere_geom]), float(model.geom_margin[floor]))
    gap = max(float(model.geom_gap[sphere_geom]), float(model.geom_gap[floor]))
    opt = model.opt
    if opt.enableflags & mujoco.mjtEnableBit.mjENBL_OVERRIDE:
        solref, solimp = np.array(opt.o_solref), np.array(opt.o_solimp)
        margin = float(opt.o_margin)
        friction = np.array(opt.o_friction[[0, 2, 3]])
    solref = solref.astype(float).copy()
    if (solref[0] > 0) != (solref[1] > 0):
        solref = np.array([0.02, 1.0])  # mj_defaultSolRefImp, as MuJoCo warns and replaces
    if not opt.disableflags & mujoco.mjtDisableBit.mjDSBL_REFSAFE and solref[0] > 0:
        solref[0] = max(solref[0], 2.0 * timestep_s)
    imp = solimp.astype(float).copy()
    imp[0] = min(MJ_MAXIMP, max(MJ_MINIMP, imp[0]))
    imp[1] = min(MJ_MAXIMP, max(MJ_MINIMP, imp[1]))
    imp[2] = max(0.0, imp[2])
    imp[3] = min(MJ_MAXIMP, max(MJ_MINIMP, imp[3]))
    imp[4] = max(1.0, imp[4])
    body = int(model.geom_bodyid[sphere_geom])
    tran = float(model.body_invweight0[body, 0] + model.body_invweight0[0, 0])
    return ContactParameters(
        solref=(float(solref[0]), float(solref[1])),
        solimp=(float(imp[0]), float(imp[1]), float(imp[2]), float(imp[3]), float(imp[4])),
        friction=(float(friction[0]), float(friction[0])),
        condim=condim,
        pyramidal=opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL,
        impratio=float(opt.impratio),
        margin_m=margin - gap,
        tran_inv_kg=tran,
        floor_height_m=float(model.geom_pos[floor][2]),
    )


class SoftContactAcceleration:
    """Three rows per closed point: MuJoCo's normal law, then its tangential law on x and y.

    The rows hold where every edge of the point's pyramid carries force: the plan's friction
    pyramid uses `ContactParameters.law_friction` with this law. A closed point above the
    floor (beyond the margin) has no contact in MuJoCo: its force is zero (three rows
    ``f = 0``) and it moves freely.

    Args:
        parameters: Per robot contact point (`Robot.foot` order), its MuJoCo parameters.
        radius_m: The contact spheres' radius [m].
    """

    def __init__(self, parameters: tuple[ContactParameters, ...], radius_m: float) -> None:
        self.parameters, self._radius = parameters, radius_m

    def set_target(self, closed: tuple[int, ...], positions: np.ndarray) -> None:
        """Nothing to anchor: the law follows the state (kept for `ContactAcceleration`'s API)."""

    def distance(self, terms: StepTerms, i: int) -> float:
        """The ``i``-th closed point's distance to the floor (``efc_pos``; < 0 inside) [m]."""
        par = self.parameters[terms.closed[i]]
        return float(terms.contact_position[i, 2] - self._radius - par.floor_height_m)

    def compute_equalities(self, terms: StepTerms) -> Equality:
        """Three rows per closed point: x and y (tangential law), z (normal law).

        The points' scalars (distance, impedance, regularisers) per point; the rows of all
        points written at once, their ``J q̇`` as one matrix product.
        """
        lay = terms.layout
        n, nv = lay.n_contacts, lay.nv
        A = np.zeros((3 * n, lay.n_x))
        b = np.zeros(3 * n)
        if n == 0:
            return Equality(A, b)
        share = np.zeros((3 * n, 1))  # per row: x and y at MuJoCo's contact point, z at 0
        v, laws, opened = terms.v, [], []
        for i, p in enumerate(terms.closed):
            par, dist = self.parameters[p], self.distance(terms, i)
            if dist > par.margin_m + OPEN_TOLERANCE_M:  # MuJoCo has no contact there: f = 0
                opened.append(i)
                continue
            imp, _ = par.impedance(dist)
            r_n, r_t = par.law_regularisers(dist, imp)
            # MuJoCo's contact point: radius + dist / 2 below the centre (mid-penetration)
            share[3 * i : 3 * i + 2] = (self._radius + 0.5 * dist) / self._radius
            c = nv + 3 * i
            A[3 * i, c] = A[3 * i + 1, c + 1] = r_t
            A[3 * i + 2, c + 2] = r_n
            laws.append((i, par, dist, imp))
        centre, lowest = terms.contact_jacobian, terms.force_jacobian
        jac = A[:, :nv]
        np.add(centre, share * (lowest - centre), out=jac)
        jac[2::3] = centre[2::3]  # the centre's height moves as the lowest point's
        rates = jac @ v  # every row's J q̇ in one product (x, y: the law's; z: the centre's)
        for i, par, dist, imp in laws:
            b[3 * i] = -par.damping * float(rates[3 * i])
            b[3 * i + 1] = -par.damping * float(rates[3 * i + 1])
            b[3 * i + 2] = par.reference(dist, float(rates[3 * i + 2]), imp)
        for i in opened:
            A[3 * i : 3 * i + 3, :nv] = 0.0
            A[3 * i : 3 * i + 3, nv + 3 * i : nv + 3 * i + 3] = np.eye(3)
        return Equality(A, b)
