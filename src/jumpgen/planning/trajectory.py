"""The one trajectory protocol of jumpgen and its generic implementations.

Every trajectory is scalar-valued on a time domain ``[t_start, t_end]``; ``pos``, ``vel`` and
``acc`` accept a float (and return a float) or an array (and return an array of the same shape).

Outside the domain values are clamped (held):

* before ``t_start`` the *start state* is returned (position, velocity and acceleration at
  ``t_start``; every planner trajectory starts at rest, so this is a hold at rest);
* after ``t_end`` the *end position* is returned with zero velocity and zero acceleration.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Protocol, overload, runtime_checkable

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Samples:
    """Position, velocity and acceleration of a trajectory sampled at given times.

    Attributes:
        pos: Positions, same shape as the times [unit of the trajectory].
        vel: First time derivatives [unit/s].
        acc: Second time derivatives [unit/s²].
    """

    pos: FloatArray
    vel: FloatArray
    acc: FloatArray


@runtime_checkable
class Trajectory(Protocol):
    """A scalar trajectory with two time derivatives on ``[t_start, t_end]`` (held outside)."""

    @property
    def t_start(self) -> float:
        """Start of the domain [s]."""
        ...

    @property
    def t_end(self) -> float:
        """End of the domain [s]."""
        ...

    @overload
    def pos(self, t: float) -> float: ...
    @overload
    def pos(self, t: FloatArray) -> FloatArray: ...
    def pos(self, t: float | FloatArray) -> float | FloatArray:
        """Position at time(s) ``t`` [s]."""
        ...

    @overload
    def vel(self, t: float) -> float: ...
    @overload
    def vel(self, t: FloatArray) -> FloatArray: ...
    def vel(self, t: float | FloatArray) -> float | FloatArray:
        """Velocity at time(s) ``t`` [s]."""
        ...

    @overload
    def acc(self, t: float) -> float: ...
    @overload
    def acc(self, t: FloatArray) -> FloatArray: ...
    def acc(self, t: float | FloatArray) -> float | FloatArray:
        """Acceleration at time(s) ``t`` [s]."""
        ...

    def sample(self, ts: FloatArray) -> Samples:
        """Sample position, velocity and acceleration at the times ``ts`` [s]."""
        ...


def _out(values: FloatArray, scalar: bool) -> float | FloatArray:
    return float(values.reshape(())) if scalar else values


class ClampedTrajectory(ABC):
    """Base class: subclasses evaluate inside the domain, this class clamps outside it.

    Subclasses implement ``_eval(t, order)`` for ``t`` inside ``[t_start, t_end]`` (array in,
    array out, order 0, 1 or 2) and set ``t_start``/``t_end``.
    """

    t_start: float
    t_end: float

    @abstractmethod
    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        """Evaluate derivative ``order`` at times inside the domain."""

    def _clamped(self, t: float | FloatArray, order: int) -> float | FloatArray:
        ta = np.asarray(t, dtype=float)
        flat = np.atleast_1d(ta).ravel()
        inner = np.clip(flat, self.t_start, self.t_end)
        values = np.array(self._eval(inner, order), dtype=float)
        if order > 0:
            values[flat > self.t_end] = 0.0
        return _out(values.reshape(ta.shape), ta.ndim == 0)

    @overload
    def pos(self, t: float) -> float: ...
    @overload
    def pos(self, t: FloatArray) -> FloatArray: ...
    def pos(self, t: float | FloatArray) -> float | FloatArray:
        """Position at time(s) ``t`` [s] (held outside the domain)."""
        return self._clamped(t, 0)

    @overload
    def vel(self, t: float) -> float: ...
    @overload
    def vel(self, t: FloatArray) -> FloatArray: ...
    def vel(self, t: float | FloatArray) -> float | FloatArray:
        """Velocity at time(s) ``t`` [s] (zero after the end)."""
        return self._clamped(t, 1)

    @overload
    def acc(self, t: float) -> float: ...
    @overload
    def acc(self, t: FloatArray) -> FloatArray: ...
    def acc(self, t: float | FloatArray) -> float | FloatArray:
        """Acceleration at time(s) ``t`` [s] (zero after the end)."""
        return self._clamped(t, 2)

    def _eval_all(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """All three orders at times inside the domain (override when they share work)."""
        return self._eval(t, 0), self._eval(t, 1), self._eval(t, 2)

    def sample(self, ts: FloatArray) -> Samples:
        """Sample position, velocity and acceleration at the times ``ts`` [s]."""
        ta = np.asarray(ts, dtype=float)
        flat = np.atleast_1d(ta).ravel()
        after = flat > self.t_end
        out = []
        for order, v in enumerate(self._eval_all(np.clip(flat, self.t_start, self.t_end))):
            values = np.array(v, dtype=float)
            if order > 0:
                values[after] = 0.0
            out.append(values.reshape(ta.shape))
        return Samples(*out)


class ConstantTrajectory(ClampedTrajectory):
    """A constant value on ``[t_start, t_end]`` (zero velocity and acceleration).

    Args:
        value: The constant position.
        t_start: Start of the domain [s].
        t_end: End of the domain [s].
    """

    def __init__(self, value: float, t_start: float = 0.0, t_end: float = 0.0) -> None:
        self.value = float(value)
        self.t_start = float(t_start)
        self.t_end = float(t_end)

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        return np.full_like(t, self.value if order == 0 else 0.0)


class WindowedTrajectory(ClampedTrajectory):
    """Another trajectory restricted to the domain ``[t_start, t_end]`` (clamped outside).

    Args:
        inner: The trajectory to evaluate inside the window.
        t_start: Start of the window [s].
        t_end: End of the window [s].
    """

    def __init__(self, inner: Trajectory, t_start: float, t_end: float) -> None:
        self.inner = inner
        self.t_start, self.t_end = float(t_start), float(t_end)

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        f = (self.inner.pos, self.inner.vel, self.inner.acc)[order]
        return np.asarray(f(t), dtype=float)


class DelayedTrajectory(ClampedTrajectory):
    """Another trajectory started ``delay`` seconds later: ``pos(t) = inner.pos(t - delay)``.

    Args:
        inner: The trajectory to delay.
        delay: Time shift [s], >= 0.
    """

    def __init__(self, inner: Trajectory, delay: float) -> None:
        self.inner, self.delay = inner, float(delay)
        self.t_start, self.t_end = inner.t_start + self.delay, inner.t_end + self.delay

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        f = (self.inner.pos, self.inner.vel, self.inner.acc)[order]
        # clip against rounding of (t + delay) - delay at the ends of the inner domain
        tau = np.clip(np.asarray(t, dtype=float) - self.delay, self.inner.t_start, self.inner.t_end)
        return np.asarray(f(tau), dtype=float)

    def _eval_all(self, t: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        tau = np.clip(np.asarray(t, dtype=float) - self.delay, self.inner.t_start, self.inner.t_end)
        s = self.inner.sample(tau)
        return s.pos, s.vel, s.acc


class PausedTrajectory(ClampedTrajectory):
    """Another trajectory held still for ``duration`` seconds from ``at`` on, then resumed.

    ``pos(t) = inner.pos(t)`` before ``at``, ``inner.pos(at)`` during the pause (zero velocity
    and acceleration) and ``inner.pos(t - duration)`` after it. A pause where the inner
    trajectory moves makes its velocity jump: `jumpgen.planning.references` checks that the
    motion is at rest there.

    Args:
        inner: The trajectory to pause.
        at: Start of the pause [s].
        duration: Length of the pause [s], > 0.
    """

    def __init__(self, inner: Trajectory, at: float, duration: float) -> None:
        self.inner, self.at, self.duration = inner, float(at), float(duration)
        self.t_start = inner.t_start
        self.t_end = inner.t_end + self.duration if inner.t_end >= self.at else inner.t_end

    def _eval(self, t: FloatArray, order: int) -> FloatArray:
        f = (self.inner.pos, self.inner.vel, self.inner.acc)[order]
        t = np.asarray(t, dtype=float)
        paused = (t >= self.at) & (t < self.at + self.duration)
        tau = np.where(t < self.at, t, np.where(paused, self.at, t - self.duration))
        values = np.array(f(tau), dtype=float)
        if order > 0:
            values[paused] = 0.0
        return values
