"""Speed of the simulation loop (`jumpgen.sim.simulate`) against raw ``mj_step`` (its floor).

Prints one JSON object, all in one process on the built-in robot's Arm Swing (planned once,
default configuration, the plan's feed-forward torques as `run_scenario` gives them):
- ``simulate_s``: median wall time of `simulate` (model copy, settling, control table, the
  stepping loop with recording and the status rules, the table and the metrics);
- ``raw_s``: median wall time of the floor: the same model (`build_sim_model`), the same
  initial state, ``mj_step`` of the same number of physics steps (settling and motion), each
  with the same control row as `simulate` applies (so the contacts, and what a step costs,
  are the same), nothing else;
- ``ratio`` = simulate_s / raw_s, ``ratio_min`` the same of the fastest runs (the two are
  timed alternately, so a change of the machine's load affects both), ``ratio_cpu`` that of
  the medians of the process's CPU time (less sensitive to other processes on the machine);
- ``steps``: physics steps of one run (settling + motion), ``samples``: recorded rows;
- ``us_per_step`` / ``raw_us_per_step``: ``simulate_s`` / ``raw_s`` per physics step [µs].

Usage: python benchmarks/bench_sim.py --json [--repeats N]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import mujoco
import numpy as np

from jumpgen.config import default_config
from jumpgen.experiments.pipeline import plan_jump
from jumpgen.planning.scenarios import Scenario
from jumpgen.robot import load_robot
from jumpgen.sim import simulate
from jumpgen.sim.run import initial_state
from jumpgen.sim.servo_targets import servo_controls
from jumpgen.sim.setup import build_sim_model


def time_simulate(robot, traj, cfg, torques):  # type: ignore[no-untyped-def]
    """Wall and CPU time of one `simulate` [s] and its result."""
    t0, c0 = time.perf_counter(), time.process_time()
    res = simulate(robot, traj, cfg, feedforward_nm=torques)
    return time.perf_counter() - t0, time.process_time() - c0, res


def raw_setup(robot, traj, cfg, torques, motion_steps: int):  # type: ignore[no-untyped-def]
    """The floor's inputs: the model, the initial state, the settling steps, the controls."""
    p = cfg.sim
    sm = build_sim_model(robot, p)
    qpos0, hold = initial_state(sm, traj)
    n_all = math.ceil((float(traj.t[-1] - traj.t[0]) + p.max_flight_s) / sm.timestep_s) + 1
    ctrl = servo_controls(sm, traj, n_all, torques)[:motion_steps]
    return sm.model, qpos0, hold, round(p.settle_s / sm.timestep_s), ctrl


def time_raw(model, qpos0, hold, n_settle: int, ctrl) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    """Wall and CPU time of raw ``mj_step`` of the same steps and controls [s]."""
    data = mujoco.MjData(model)
    data.qpos[:] = qpos0
    data.ctrl[:] = hold
    t0, c0 = time.perf_counter(), time.process_time()
    for _ in range(n_settle):
        mujoco.mj_step(model, data)
    data.time = 0.0
    for row in ctrl:
        data.ctrl[:] = row
        mujoco.mj_step(model, data)
    return time.perf_counter() - t0, time.process_time() - c0


def main() -> None:
    """Run the benchmark and print the JSON figures."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--json", action="store_true", help="print JSON only (the default output)")
    ap.add_argument("--repeats", type=int, default=7)
    args = ap.parse_args()
    robot, cfg = load_robot(), default_config()
    planned = plan_jump(robot, cfg, Scenario.ARM_SWING)
    traj = planned.trajectory
    torques = planned.dynamics.joint_torques_nm if cfg.sim.feedforward == "plan" else None
    _, _, res = time_simulate(robot, traj, cfg, torques)  # warm-up
    motion_steps = round(float(res.table["t"][-1]) / res.timestep_s) + 1
    floor = raw_setup(robot, traj, cfg, torques, motion_steps)
    sim_times, raw_times, sim_cpu, raw_cpu = [], [], [], []
    for _ in range(args.repeats):  # interleaved, so a change of the machine's load hits both
        wall, cpu = time_raw(*floor)
        raw_times.append(wall)
        raw_cpu.append(cpu)
        wall, cpu, res = time_simulate(robot, traj, cfg, torques)
        sim_times.append(wall)
        sim_cpu.append(cpu)
    sim_s, raw_s = statistics.median(sim_times), statistics.median(raw_times)
    steps = floor[3] + motion_steps
    out: dict[str, float | int | str] = {
        "simulate_s": round(sim_s, 4),
        "raw_s": round(raw_s, 4),
        "ratio": round(sim_s / raw_s, 3),
        "ratio_min": round(min(sim_times) / min(raw_times), 3),
        "ratio_cpu": round(statistics.median(sim_cpu) / statistics.median(raw_cpu), 3),
        "steps": steps,
        "samples": len(res.table["t"]),
        "us_per_step": round(1e6 * sim_s / steps, 2),
        "raw_us_per_step": round(1e6 * raw_s / steps, 2),
        "status": res.status.value,
        "jump_height_m": round(float(res.metrics.jump_height_m), 6),
        "mujoco": mujoco.__version__,
        "numpy": np.__version__,
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
