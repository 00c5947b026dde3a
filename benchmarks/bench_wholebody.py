"""Speed of the whole-body resolution step (§II-F) against its floor and against pink.

Prints one JSON object:
- ``us_per_tick``: median time of one resolution step (`GroundStepper.step`) on the 22-DOF model;
- ``floor_us``: median, same process and model, of computeCentroidalMap + jacobianCenterOfMass
  + the toe frame Jacobian + one numpy solve of the KKT size (the least any Python
  implementation of this step can cost);
- ``ratio`` = us_per_tick / floor_us;
- ``jump_ms``: resolving one whole Arm Swing jump at 1 kHz (median of runs);
- ``jump_ms_limits``: the same at a 7.5 cm stroke, where the joint-rate bounds are active near
  take-off (``limits_active_ms`` of the plan), each such step a QP (DAQP);
- ``limited_steps``, ``limited_step_us``, ``qp_us``, ``daqp_us``: the ground steps of that
  plan (to the SLIP take-off) that meet a limit, the median time of such a whole step, of its
  constrained solve (`KKTSolver.solve_constrained`: elimination, QP, active set) and of DAQP
  alone on the same matrices;
- ``pink_us`` / ``pink_ratio`` when pin-pink is installed: pink's ``solve_ik`` with COM, toe
  frame and posture tasks on the same model with the daqp solver.

Usage: python benchmarks/bench_wholebody.py --json [--repeats N]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np
import pinocchio as pin

from jumpgen.config import default_config, with_value
from jumpgen.planning.references import plan_references
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import load_robot
from jumpgen.wholebody.body_model import planning_body
from jumpgen.wholebody.ground_phase import GroundStepper
from jumpgen.wholebody.kkt import solve_reduced_qp
from jumpgen.wholebody.layout import N_STATE
from jumpgen.wholebody.limits import Constraint
from jumpgen.wholebody.problem import build_problem
from jumpgen.wholebody.reference_samples import sample_references
from jumpgen.wholebody.resolution import resolve_wholebody
from jumpgen.wholebody.tasks import N_ROWS


def _median_us(samples: list[int]) -> float:
    return statistics.median(samples) / 1e3


def bench_step(robot, cfg, refs, repeats: int) -> float:  # type: ignore[no-untyped-def]
    p = build_problem(robot, cfg)
    rs = sample_references(refs, cfg.wholebody.rate_hz, hold_arms=False)
    dt, samples = 1.0 / cfg.wholebody.rate_hz, []
    for _ in range(repeats):
        stepper, s = GroundStepper(p, cfg, rs), p.s0.copy()
        for k in range(len(rs.t)):
            t0 = time.perf_counter_ns()
            sd = stepper.step(k, s)
            samples.append(time.perf_counter_ns() - t0)
            s = s + dt * sd
    return _median_us(samples)


def bench_floor(robot, cfg, n: int) -> float:  # type: ignore[no-untyped-def]
    model = robot.pin_model
    data = model.createData()
    fid = model.getFrameId(robot.spec.sites["toe"].left)
    q = robot.stance_q(cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0])
    size = N_STATE + N_ROWS
    rng = np.random.default_rng(0)
    K, rhs = rng.normal(size=(size, size)) + size * np.eye(size), rng.normal(size=size)
    samples = []
    for _ in range(n):
        t0 = time.perf_counter_ns()
        pin.computeCentroidalMap(model, data, q)
        pin.jacobianCenterOfMass(model, data, q, False)
        pin.computeFrameJacobian(model, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        np.linalg.solve(K, rhs)
        samples.append(time.perf_counter_ns() - t0)
    return _median_us(samples)


def bench_limited(robot, cfg, refs, repeats: int) -> dict[str, float | int]:  # type: ignore[no-untyped-def]
    """The ground steps that meet a limit: whole step, constrained solve, DAQP alone [µs]."""
    p = build_problem(robot, cfg)
    rs = sample_references(refs, cfg.wholebody.rate_hz, hold_arms=False)
    dt, clock = 1.0 / cfg.wholebody.rate_hz, time.perf_counter_ns
    steps: list[int] = []
    solves: list[int] = []
    qps: list[int] = []
    n_limited = 0
    for _ in range(repeats):
        stepper, s = GroundStepper(p, cfg, rs), p.s0.copy()
        solver, kin, n_limited = stepper.solver, stepper.kinematics, 0
        for k in range(len(rs.t)):
            t0 = clock()
            sd = stepper.step(k, s)
            t1 = clock()
            s = s + dt * sd
            free = solver.solve().tolist()  # the step's unconstrained rates, solved again
            if all(limit.is_satisfied(kin, free) for limit in solver.limits):
                continue
            n_limited += 1
            steps.append(t1 - t0)
            constraint = Constraint.stack(
                [limit.compute_qp_inequalities(kin) for limit in solver.limits]
            )
            t0 = clock()
            solver.solve_constrained(constraint)
            t1 = clock()
            qp = solver.reduced_qp(constraint)
            t2 = clock()
            solve_reduced_qp(qp)
            t3 = clock()
            solves.append(t1 - t0)
            qps.append(t3 - t2)
    if not steps:
        return {"limited_steps": 0}
    return {
        "limited_steps": n_limited,
        "limited_step_us": round(_median_us(steps), 2),
        "qp_us": round(_median_us(solves), 2),
        "daqp_us": round(_median_us(qps), 2),
    }


def bench_jump(robot, cfg, refs, repeats: int) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        resolve_wholebody(robot, refs, cfg)
        times.append(time.perf_counter() - t0)
    return statistics.median(times) * 1e3


def bench_pink(robot, cfg, n: int) -> float | None:  # type: ignore[no-untyped-def]
    try:
        import pink
        from pink.tasks import ComTask, FrameTask, PostureTask
    except ImportError:
        return None
    model = robot.pin_model
    q = robot.stance_q(cfg.arm.shoulder_keyframes_rad[0], cfg.arm.elbow_keyframes_rad[0])
    conf = pink.Configuration(model, model.createData(), q)
    com = ComTask(cost=1.0)
    com.set_target(pin.centerOfMass(model, model.createData(), q) + np.array([0.01, 0, -0.01]))
    toe = FrameTask(robot.spec.sites["toe"].left, position_cost=10.0, orientation_cost=0.0)
    toe.set_target_from_configuration(conf)
    posture = PostureTask(cost=1e-3)
    posture.set_target(q)
    tasks, dt, samples = [com, toe, posture], 1e-3, []
    for _ in range(n):
        t0 = time.perf_counter_ns()
        v = pink.solve_ik(conf, tasks, dt, solver="daqp")
        conf.integrate_inplace(v, dt)
        samples.append(time.perf_counter_ns() - t0)
    return _median_us(samples)


def main() -> None:
    """Run the benchmark and print the JSON figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print JSON only (the default output)")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    robot, cfg = load_robot(), default_config()
    refs = plan_references(planning_body(robot, cfg), cfg, Scenario.ARM_SWING)
    bench_jump(robot, cfg, refs, 1)  # warm-up
    us = bench_step(robot, cfg, refs, args.repeats)
    floor = bench_floor(robot, cfg, 5000)
    out: dict[str, float | int | str | None] = {
        "us_per_tick": round(us, 2),
        "floor_us": round(floor, 2),
        "ratio": round(us / floor, 3),
        "jump_ms": round(bench_jump(robot, cfg, refs, args.repeats), 2),
        "ticks_per_jump": len(sample_references(refs, cfg.wholebody.rate_hz, False).t),
        "dof": robot.dof,
    }
    big = with_value(cfg, "slip.stroke_amplitude_m", 0.075)
    refs_big = plan_references(planning_body(robot, big), big, Scenario.ARM_SWING)
    out["jump_ms_limits"] = round(bench_jump(robot, big, refs_big, args.repeats), 2)
    res = resolve_wholebody(robot, refs_big, big).residuals
    out["limits_active_ms"] = round(1e3 * res.limits_active_s, 1)
    out.update(bench_limited(robot, big, refs_big, args.repeats))
    pink_us = bench_pink(robot, cfg, 2000)
    if pink_us is not None:
        out["pink_us"] = round(pink_us, 2)
        out["pink_ratio"] = round(pink_us / us, 2)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
