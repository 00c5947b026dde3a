"""Speed of the dynamic whole-body step (wholebody.method = "dynamic"), in one process.

Prints one JSON object (the built-in robot's Arm Swing unless ``--robot`` / ``--config``):
- ``dynamic_step_us``: median time of one dynamic step (`DynamicStepper.solve`: the Pinocchio
  terms, every task and constraint row, the QP) over a whole jump, flight included;
- ``kinematic_step_us``: median time of one kinematic whole-body step (`GroundStepper.step`,
  the paper's Eqs. 4-10) of the same robot and scenario; ``ratio_to_kinematic``;
- ``mj_step_us``: median time of one raw ``mujoco.mj_step`` of the same robot standing (the
  simulation's model and timestep); ``ratio_to_mj_step``;
- ``qp_us``: median of the step's QP (`StepQP.solve`: cost rows stacked, DAQP);
  ``floor_us``: DAQP alone on the same matrices (the least this QP can cost);
  ``ratio_to_floor`` = dynamic_step_us / floor_us;
- ``solvers``: on the matrices of every step whose limits all held hard, each installed
  solver's median time [µs], its largest difference from DAQP in q̈ [rad/s²] and in the
  forces [N], and the steps it failed: DAQP (the one chosen), proxsuite (dense, 1e-9),
  quadprog (``meq`` equalities);
- ``plan_s``: planning the whole jump (`plan_jump`: references, the dynamic resolution, the
  feasibility checks), median wall time of ``--repeats`` runs; ``plan_cpu_s`` the same in
  process time; ``jump_s`` the jump's duration (the trajectory, flight part included);
  ``plan_over_jump`` = plan_s / jump_s (< 1: planning is faster than the jump lasts);
  ``references_cpu_s``, ``resolution_cpu_s``, ``checks_cpu_s``: its three parts in process
  time (median), ``parts_cpu_over_jump`` their sum over jump_s;
- ``steps``, ``dof``, ``load_average`` (the machine's 1-minute load when it ended).

Usage: python benchmarks/bench_dynamic.py --json [--repeats N] [--robot TOML] [--config TOML]
       [--plan-only SCENARIO] (only the planning figures, of that scenario)
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import mujoco
import numpy as np

import bench_wholebody  # the kinematic step, timed as benchmarks/bench_wholebody.py times it
import jumpgen.wholebody.dynamic.stepper as dynamic_stepper
from jumpgen.config import JumpgenConfig, default_config, with_value
from jumpgen.config.io import load_config
from jumpgen.experiments.pipeline import plan_jump, planned_dynamics
from jumpgen.planning.references import plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import Robot, load_robot
from jumpgen.robot.freejoint import pin_to_mj_qpos
from jumpgen.sim.setup import build_sim_model
from jumpgen.wholebody.body_model import planning_body
from jumpgen.wholebody.dynamic import qp
from jumpgen.wholebody.dynamic.constraints import Equality
from jumpgen.wholebody.limits import Constraint
from jumpgen.wholebody.resolution import resolve_wholebody

clock = time.perf_counter_ns


def _median_us(samples: Sequence[int]) -> float:
    return statistics.median(samples) / 1e3


@dataclass(frozen=True)
class StepProblem:
    """The QP of one dynamic step as the stepper handed it to `StepQP.solve`."""

    rows: list[qp.CostRows]
    eq: Equality
    tiers: list[Constraint]
    regularisation: np.ndarray
    solution: qp.StepSolution


class _RecordingQP(qp.StepQP):
    """`StepQP` that keeps every step's problem and times its solve."""

    def __init__(self) -> None:
        super().__init__()
        self.problems: list[StepProblem] = []
        self.times: list[int] = []

    def solve(
        self,
        rows: Sequence[qp.CostRows],
        eq: Equality,
        tiers: Sequence[Constraint],
        regularisation: np.ndarray,
    ) -> qp.StepSolution:
        t0 = clock()
        sol = super().solve(rows, eq, tiers, regularisation)
        self.times.append(clock() - t0)
        self.problems.append(StepProblem(list(rows), eq, list(tiers), regularisation, sol))
        return sol


def bench_dynamic_steps(robot: Robot, cfg: JumpgenConfig) -> tuple[list[int], _RecordingQP]:
    """One dynamic resolution with every step timed, and its QPs kept."""
    refs = plan_references(planning_body(robot, cfg), cfg, Scenario.ARM_SWING)
    recorder = _RecordingQP()
    step_times: list[int] = []
    solve, step_qp = dynamic_stepper.DynamicStepper.solve, dynamic_stepper.StepQP

    def timed(self, k, q, v, closed):  # type: ignore[no-untyped-def]
        t0 = clock()
        out = solve(self, k, q, v, closed)
        step_times.append(clock() - t0)
        return out

    # the stepper builds its QP from the stepper module's StepQP: the recording one here
    dynamic_stepper.StepQP = lambda: recorder  # type: ignore[misc,assignment]
    dynamic_stepper.DynamicStepper.solve = timed  # type: ignore[method-assign]
    try:
        resolve_wholebody(robot, refs, cfg)
    finally:
        dynamic_stepper.DynamicStepper.solve = solve  # type: ignore[method-assign]
        dynamic_stepper.StepQP = step_qp  # type: ignore[misc]
    return step_times, recorder


def bench_kinematic_step(robot: Robot, cfg: JumpgenConfig, repeats: int) -> float:
    """Median `GroundStepper.step` of the paper's method on the same scenario [µs]
    (`bench_wholebody.bench_step`, the kinematic benchmark's own timing)."""
    refs = plan_references(planning_body(robot, cfg), cfg, Scenario.ARM_SWING)
    return float(bench_wholebody.bench_step(robot, cfg, refs, repeats))


def bench_mj_step(robot: Robot, cfg: JumpgenConfig, n: int) -> float:
    """Median raw ``mj_step`` of the robot standing on the floor under its servos [µs]."""
    sim = build_sim_model(robot, cfg.sim)
    model = sim.model
    data = mujoco.MjData(model)
    q = robot.stance_q(cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0])
    data.qpos[:] = pin_to_mj_qpos(q)
    for a in range(model.nu):  # each position servo holds its joint's stance angle
        data.ctrl[a] = data.qpos[model.jnt_qposadr[model.actuator_trnid[a, 0]]]
    mujoco.mj_forward(model, data)
    samples = []
    for _ in range(n):
        t0 = clock()
        mujoco.mj_step(model, data)
        samples.append(clock() - t0)
    return _median_us(samples)


def _stacked(p: StepProblem) -> tuple[np.ndarray, ...]:
    """``(H, g, A, upper, lower, sense)`` of a step as `StepQP` gives them to DAQP."""
    H, g = qp.cost_matrices(p.rows, len(p.regularisation), p.regularisation)
    c = Constraint.stack(p.tiers)
    m_eq = len(p.eq.b)
    A = np.vstack((p.eq.A, c.G))
    upper = np.concatenate((p.eq.b, c.h))
    lower = np.concatenate((p.eq.b, np.full(len(c.h), -qp.INFINITY)))
    sense = np.zeros(len(upper), dtype=np.intc)
    sense[:m_eq] = qp.EQUALITY
    return H, g, A, upper, lower, sense


Solver = Callable[[tuple[np.ndarray, ...], int], np.ndarray | None]


def _daqp(m: tuple[np.ndarray, ...], m_eq: int) -> np.ndarray | None:
    return qp._daqp(*m)


def _proxsuite(m: tuple[np.ndarray, ...], m_eq: int) -> np.ndarray | None:
    import proxsuite

    H, g, A, upper, _, _ = m
    n, m_in = len(g), len(upper) - m_eq
    prob = proxsuite.proxqp.dense.QP(n, m_eq, m_in)
    prob.settings.eps_abs, prob.settings.eps_rel = 1e-9, 0.0
    prob.init(H, g, A[:m_eq], upper[:m_eq], A[m_eq:], np.full(m_in, -1e20), upper[m_eq:])
    prob.solve()
    solved = prob.results.info.status == proxsuite.proxqp.QPSolverOutput.PROXQP_SOLVED
    return np.asarray(prob.results.x).copy() if solved else None


def _quadprog(m: tuple[np.ndarray, ...], m_eq: int) -> np.ndarray | None:
    import quadprog

    H, g, A, upper, _, _ = m
    try:  # quadprog: min ½ xᵀ H x − aᵀ x s.t. Cᵀ x ≥ b, the first meq as equalities
        return np.asarray(quadprog.solve_qp(H, -g, -A.T, -upper, m_eq)[0])
    except ValueError:  # "constraints are inconsistent" (the flat foot's dependent rows)
        return None


def solvers() -> dict[str, Solver]:
    """The candidates installed (DAQP always)."""
    out: dict[str, Solver] = {"daqp": _daqp}
    for name, solve in (("proxsuite", _proxsuite), ("quadprog", _quadprog)):
        try:
            __import__(name)
        except ImportError:
            continue
        out[name] = solve
    return out


SolverTable = dict[str, dict[str, float]]


def bench_solvers(problems: list[StepProblem], nv: int) -> tuple[float, SolverTable]:
    """DAQP's time on the steps' matrices (the floor) and every solver against it."""
    hard = [p for p in problems if p.solution.tiers_kept == len(p.tiers)]
    stacked = [_stacked(p) for p in hard]
    reference = [p.solution.x for p in hard]
    out: SolverTable = {}
    floor = float("nan")
    for name, solve in solvers().items():
        times, d_acc, d_force, failed = [], 0.0, 0.0, 0
        for m, p, x_ref in zip(stacked, hard, reference, strict=True):
            t0 = clock()
            x = solve(m, len(p.eq.b))
            times.append(clock() - t0)
            if x is None:
                failed += 1
                continue
            d_acc = max(d_acc, float(np.abs(x[:nv] - x_ref[:nv]).max()))
            d_force = max(d_force, float(np.abs(x[nv:] - x_ref[nv:]).max(initial=0.0)))
        out[name] = {
            "us": round(_median_us(times), 1),
            "max_diff_acc_rad_s2": float(f"{d_acc:.2g}"),
            "max_diff_force_n": float(f"{d_force:.2g}"),
            "failed_steps": failed,
        }
        if name == "daqp":
            floor = _median_us(times)
    out["daqp"]["steps"] = len(hard)
    return floor, out


@dataclass(frozen=True)
class PlanParts:
    """One `plan_jump` in its three parts, process time [s], and the jump's duration.

    Attributes:
        references_s: `plan_references` (with the planning body).
        resolution_s: `resolve_wholebody` (the dynamic resolution).
        checks_s: `planned_dynamics` (the feasibility checks: `plan_dynamics` and its checks).
        jump_s: The trajectory's duration, flight part included [s].
    """

    references_s: float
    resolution_s: float
    checks_s: float
    jump_s: float

    @property
    def total_s(self) -> float:
        """The three parts together [s]."""
        return self.references_s + self.resolution_s + self.checks_s


def plan_parts(robot: Robot, cfg: JumpgenConfig, scenario: Scenario) -> PlanParts:
    """`plan_jump`'s three parts timed one by one, as `plan_jump` calls them."""
    clock_s = time.process_time
    c0 = clock_s()
    refs = plan_references(planning_body(robot, cfg), cfg, scenario)
    c1 = clock_s()
    traj = resolve_wholebody(robot, refs, cfg)
    c2 = clock_s()
    planned_dynamics(robot, cfg, traj)
    c3 = clock_s()
    return PlanParts(c1 - c0, c2 - c1, c3 - c2, float(traj.t[-1] - traj.t[0]))


def bench_plan(
    robot: Robot, cfg: JumpgenConfig, repeats: int, scenario: Scenario = Scenario.ARM_SWING
) -> dict[str, float]:
    """Planning one whole jump against the jump's duration, and its parts (process time).

    ``plan_*`` time `plan_jump` itself; ``references_cpu_s``, ``resolution_cpu_s`` and
    ``checks_cpu_s`` its three parts (`plan_parts`, median over ``repeats``), and
    ``parts_cpu_over_jump`` their sum over the jump's duration.
    """
    wall, cpu = [], []
    duration = 0.0
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        planned = plan_jump(robot, cfg, scenario)
        wall.append(time.perf_counter() - t0)
        cpu.append(time.process_time() - c0)
        duration = float(planned.trajectory.t[-1] - planned.trajectory.t[0])
    parts = [plan_parts(robot, cfg, scenario) for _ in range(repeats)]
    plan_s, plan_cpu_s = statistics.median(wall), statistics.median(cpu)
    total = statistics.median(p.total_s for p in parts)
    return {
        "plan_s": round(plan_s, 3),
        "plan_cpu_s": round(plan_cpu_s, 3),
        "jump_s": round(duration, 3),
        "plan_over_jump": round(plan_s / duration, 3),
        "plan_cpu_over_jump": round(plan_cpu_s / duration, 3),
        "references_cpu_s": round(statistics.median(p.references_s for p in parts), 3),
        "resolution_cpu_s": round(statistics.median(p.resolution_s for p in parts), 3),
        "checks_cpu_s": round(statistics.median(p.checks_s for p in parts), 3),
        "parts_cpu_over_jump": round(total / duration, 3),
    }


def _load() -> float:
    """The machine's 1-minute load average."""
    return round(os.getloadavg()[0], 2)


def main() -> None:
    """Run the benchmark and print the JSON figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print JSON only (the default output)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--robot", default=None, help="robot spec TOML (default: the built-in)")
    ap.add_argument("--config", default=None, help="configuration TOML (method set to dynamic)")
    ap.add_argument(
        "--plan-only",
        default=None,
        metavar="SCENARIO",
        help="only the planning figures (plan_*, the parts), of this scenario (e.g. no_swing)",
    )
    args = ap.parse_args()
    robot = load_robot(args.robot) if args.robot else load_robot()
    kinematic = load_config(args.config) if args.config else default_config()
    kinematic = with_value(kinematic, "wholebody.method", "kinematic")
    dynamic = with_value(kinematic, "wholebody.method", "dynamic")
    if args.plan_only:
        scenario = Scenario(args.plan_only)
        plan_jump(robot, dynamic, scenario)  # warm-up
        plan = bench_plan(robot, dynamic, args.repeats, scenario)
        print(json.dumps({"scenario": scenario.value, **plan, "load_average": _load()}))
        return
    plan_jump(robot, dynamic, Scenario.ARM_SWING)  # warm-up
    step_times, recorder = bench_dynamic_steps(robot, dynamic)
    step_us = _median_us(step_times)
    kin_us = bench_kinematic_step(robot, kinematic, args.repeats)
    mj_us = bench_mj_step(robot, kinematic, 5000)
    floor_us, solver_table = bench_solvers(recorder.problems, robot.pin_model.nv)
    out: dict[str, object] = {
        "dynamic_step_us": round(step_us, 1),
        "kinematic_step_us": round(kin_us, 1),
        "ratio_to_kinematic": round(step_us / kin_us, 2),
        "mj_step_us": round(mj_us, 1),
        "ratio_to_mj_step": round(step_us / mj_us, 2),
        "qp_us": round(_median_us(recorder.times), 1),
        "floor_us": round(floor_us, 1),
        "ratio_to_floor": round(step_us / floor_us, 2),
        "solvers": solver_table,
    }
    out.update(bench_plan(robot, dynamic, args.repeats))
    out["steps"] = len(step_times)
    out["dof"] = robot.dof
    out["load_average"] = _load()
    print(json.dumps(out))


if __name__ == "__main__":
    main()
