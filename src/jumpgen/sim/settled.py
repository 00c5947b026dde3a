"""Settled states kept for the next simulation that settles the same pose the same way.

Every simulation first settles its trajectory's first configuration on the floor
(`jumpgen.sim.run.settle`: ``sim.settle_s`` of physics with the servos holding it). A
calibration simulates one scenario a dozen times at different values of a parameter that
does not move the first configuration (the standing pose is the same for every stroke), so
each simulation settled the same state again: for the G1 at its 0.05 ms step, 10 000 physics
steps of the 40 000-50 000 of a run. `SettledStates` keeps the state after settling (a copy
of the whole `mujoco.MjData`: positions, velocities, controls, the solver's warm start) under
everything that decides it, and a later simulation with the same inputs starts from a copy of
it. MuJoCo is deterministic, so the run is the one it would have been, bit for bit.

The keeper is owned by its caller (one per calibration), never module state.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np

from jumpgen.config.params import SimParams
from jumpgen.robot import Robot


@dataclass(frozen=True)
class SettleKey:
    """Everything the settled state depends on.

    Attributes:
        robot: ``id`` of the robot (its model; the keeper's owner holds the robot alive).
        params: The simulation parameters (timestep, gains, settling time; the whole frozen
            dataclass, so any change of any of them is another state).
        sampled_damping: Whether the servo damping is sampled (`jumpgen.sim.run`).
        qpos: The first configuration as MuJoCo qpos, as bytes.
        hold: The servo targets held while settling, as bytes.
    """

    robot: int
    params: SimParams
    sampled_damping: bool
    qpos: bytes
    hold: bytes


def settle_key(
    robot: Robot, params: SimParams, sampled: bool, qpos: np.ndarray, hold: np.ndarray
) -> SettleKey:
    """The key of a settling: the robot, the parameters and the exact start and targets."""
    return SettleKey(
        id(robot),
        params,
        sampled,
        np.ascontiguousarray(qpos, dtype=float).tobytes(),
        np.ascontiguousarray(hold, dtype=float).tobytes(),
    )


@dataclass
class SettledStates:
    """Settled `mujoco.MjData` states by `SettleKey` (see the module docstring).

    Attributes:
        states: Key -> a private copy of the data right after settling.
        reused: How many simulations started from a kept state (for tests and logs).
    """

    states: dict[SettleKey, Any] = field(default_factory=dict)
    reused: int = 0

    def settled(self, key: SettleKey, settle: Callable[[], Any]) -> Any:
        """The data after settling: a copy of the kept state, or `settle()`'s, then kept.

        Args:
            key: What decides the state.
            settle: Makes a fresh `mujoco.MjData`, settles it and returns it.

        Returns:
            A `mujoco.MjData` of its own (the kept copy is never handed out).
        """
        kept = self.states.get(key)
        if kept is not None:
            self.reused += 1
            return copy.copy(kept)
        data: mujoco.MjData = settle()
        self.states[key] = copy.copy(data)
        return data
