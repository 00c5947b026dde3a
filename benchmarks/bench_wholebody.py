"""Speed of the whole-body resolution step (§II-F) against its floor and against pink.

Prints one JSON object:
- ``us_per_tick``: median time of one resolution step (`GroundStepper.step`) on the 22-DOF model;
- ``floor_us``: median, same process and model, of computeCentroidalMap + jacobianCenterOfMass
  + the toe frame Jacobian + one numpy solve of the KKT size (the least any Python
  implementation of this step can cost);
- ``ratio`` = us_per_tick / floor_us;
- ``jump_ms``: resolving one whole Arm Swing jump at 1 kHz (median of runs);
- ``jump_ms_limits``: the same at a 7.5 cm stroke, where the joint-rate bounds are active near
  take-off (``limits_active_ms`` of the plan), each such step a bounded least-squares solve;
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
from jumpgen.wholebody.layout import N_STATE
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
    pink_us = bench_pink(robot, cfg, 2000)
    if pink_us is not None:
        out["pink_us"] = round(pink_us, 2)
        out["pink_ratio"] = round(pink_us / us, 2)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
