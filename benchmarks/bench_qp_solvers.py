"""QP solvers on the limited whole-body steps of real plans: time and agreement.

Runs the ground stepper (`GroundStepper`) of each plan below to the SLIP take-off, and at every
step whose unconstrained rates break a limit takes the step's QP (`KKTSolver.reduced_qp`: the
role rates after the hard rows' elimination, the limits' rows ``G θ̇ ≤ h``). Each candidate
solves it; printed per candidate: the median time [µs], the largest difference of θ̇ from the
exact bounded least squares (scipy's BVLS, the solver before issue 23) [rad/s] and the largest
crossing of a row [rad/s]. Candidates whose package is not installed are skipped.

Plans: the built-in robot's Arm Swing at a 7.5 cm stroke and No Swing at 8 cm (take-off at
the SLIP's instant, where the bounds act), the G1's Arm Swing with configs/g1.toml.

Usage: python benchmarks/bench_qp_solvers.py --json
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from scipy.optimize import lsq_linear

from jumpgen.config import JumpgenConfig, default_config, with_value
from jumpgen.config.io import load_config
from jumpgen.planning.references import plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.wholebody.body_model import planning_body
from jumpgen.wholebody.ground_phase import GroundStepper
from jumpgen.wholebody.kkt import QP_DUAL_TOL, QP_PRIMAL_TOL, ReducedQP
from jumpgen.wholebody.limits import Constraint
from jumpgen.wholebody.problem import build_problem
from jumpgen.wholebody.reference_samples import sample_references

ROOT = Path(__file__).resolve().parents[1]
Solver = Callable[[ReducedQP], np.ndarray]


def limited_qps(robot: Robot, cfg: JumpgenConfig, scenario: Scenario) -> list[ReducedQP]:
    """The QPs of the steps of one plan that break a limit."""
    refs = plan_references(planning_body(robot, cfg), cfg, scenario)
    p = build_problem(robot, cfg)
    rs = sample_references(
        refs, cfg.wholebody.rate_hz, hold_arms=scenario is not Scenario.ARM_SWING
    )
    stepper, s, dt = GroundStepper(p, cfg, rs), p.s0.copy(), 1.0 / cfg.wholebody.rate_hz
    solver, kin, out = stepper.solver, stepper.kinematics, []
    for k in range(len(rs.t)):
        sd = stepper.step(k, s)
        free = solver.solve().tolist()  # the step's unconstrained rates, solved again
        if not all(limit.is_satisfied(kin, free) for limit in solver.limits):
            rows = [limit.compute_qp_inequalities(kin) for limit in solver.limits]
            out.append(solver.reduced_qp(Constraint.stack(rows)))
        s = s + dt * sd
    return out


def _box(qp: ReducedQP) -> tuple[np.ndarray, np.ndarray]:
    """The rows of ``qp`` as bounds on θ̇ (every row is ``±θ̇_j ≤ h``: the rate bounds)."""
    lo, hi = np.full(qp.G.shape[1], -np.inf), np.full(qp.G.shape[1], np.inf)
    for row, bound in zip(qp.G, qp.h, strict=True):
        (j,) = np.flatnonzero(row)
        if row[j] > 0:
            hi[j] = min(hi[j], bound / row[j])
        else:
            lo[j] = max(lo[j], bound / row[j])
    return lo, hi


def bvls(qp: ReducedQP) -> np.ndarray:
    """The same problem as bounded least squares: ``‖Lᵀ θ̇ + L⁻¹ f‖²`` with ``H = L Lᵀ``."""
    L = np.linalg.cholesky(qp.H)
    lo, hi = _box(qp)
    res = lsq_linear(L.T, -np.linalg.solve(L, qp.f), (lo, hi), method="bvls")
    return np.clip(res.x, lo, hi)


def _daqp(**settings: float) -> Solver:
    import daqp

    def solve(qp: ReducedQP) -> np.ndarray:
        x, _, flag, _ = daqp.solve(qp.H, qp.f, qp.G, qp.h, np.full(len(qp.h), -1e30), **settings)
        assert flag == 1, flag
        return np.asarray(x)

    return solve


def _qpsolvers(name: str) -> Solver:
    from qpsolvers import solve_qp

    return lambda qp: np.asarray(solve_qp(qp.H, qp.f, G=qp.G, h=qp.h, solver=name))


def _quadprog(qp: ReducedQP) -> np.ndarray:
    import quadprog

    return np.asarray(quadprog.solve_qp(qp.H, -qp.f, -qp.G.T, -qp.h, 0)[0])


def _proxsuite(eps: float) -> Solver:
    import proxsuite

    def solve(qp: ReducedQP) -> np.ndarray:
        n, m = qp.H.shape[0], len(qp.h)
        prob = proxsuite.proxqp.dense.QP(n, 0, m)
        prob.settings.eps_abs, prob.settings.eps_rel = eps, 0.0
        prob.init(qp.H, qp.f, None, None, qp.G, np.full(m, -1e20), qp.h)
        prob.solve()
        return np.asarray(prob.results.x).copy()

    return solve


def candidates() -> dict[str, Solver]:
    """Every installed candidate, by name."""
    makers: dict[str, Callable[[], Solver]] = {
        "bvls": lambda: bvls,
        "daqp_kept": lambda: _daqp(primal_tol=QP_PRIMAL_TOL, dual_tol=QP_DUAL_TOL),
        "daqp_defaults": lambda: _daqp(),
        "daqp_qpsolvers": lambda: _qpsolvers("daqp"),
        "quadprog": lambda: _quadprog,
        "proxsuite_1e-9": lambda: _proxsuite(1e-9),
    }
    out = {}
    for name, make in makers.items():
        try:
            out[name] = make()
        except ImportError:
            continue
    return out


def measure(qps: list[ReducedQP]) -> dict[str, dict[str, float]]:
    """Median time and agreement with BVLS of every candidate on ``qps``."""
    reference = [bvls(qp) for qp in qps]
    out = {}
    for name, solve in candidates().items():
        for qp in qps[:5]:
            solve(qp)  # warm-up
        times, diff, crossing = [], 0.0, 0.0
        for qp, ref in zip(qps, reference, strict=True):
            t0 = time.perf_counter_ns()
            x = solve(qp)
            times.append(time.perf_counter_ns() - t0)
            diff = max(diff, float(np.abs(x - ref).max()))
            crossing = max(crossing, float((qp.G @ x - qp.h).max()), 0.0)
        out[name] = {
            "us": round(statistics.median(times) / 1e3, 1),
            "max_diff_rad_s": float(f"{diff:.2g}"),
            "max_crossing_rad_s": float(f"{crossing:.2g}"),
        }
    return out


def main() -> None:
    """Run the benchmark and print the JSON figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print JSON only (the default output)")
    ap.parse_args()
    robot, cfg = load_robot(), default_config()
    slip = with_value(cfg, "wholebody.takeoff_rule", "slip")
    qps = limited_qps(robot, with_value(slip, "slip.stroke_amplitude_m", 0.075), Scenario.ARM_SWING)
    qps += limited_qps(robot, with_value(slip, "slip.stroke_amplitude_m", 0.08), Scenario.NO_SWING)
    g1 = load_robot(ROOT / "robots" / "g1" / "robot.toml")
    g1_qps = limited_qps(g1, load_config(ROOT / "configs" / "g1.toml"), Scenario.ARM_SWING)
    out = {
        "built_in": {"limited_steps": len(qps), "solvers": measure(qps)},
        "g1": {"limited_steps": len(g1_qps), "solvers": measure(g1_qps)},
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
