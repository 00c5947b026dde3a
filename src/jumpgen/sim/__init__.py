"""MuJoCo verification of a joint trajectory; every measurement comes from the simulation.

Entry point: `simulate(robot, traj, cfg) -> SimResult`; see docs/simulation.md.
"""

from jumpgen.sim.metrics import JumpMetrics, joint_power
from jumpgen.sim.push import Push
from jumpgen.sim.result import SimResult
from jumpgen.sim.run import simulate
from jumpgen.sim.setup import SimModel, build_sim_model
from jumpgen.sim.status import SimStatus

__all__ = [
    "JumpMetrics",
    "Push",
    "SimModel",
    "SimResult",
    "SimStatus",
    "build_sim_model",
    "joint_power",
    "simulate",
]
