"""With a planned landing the flight checks cover take-off to touchdown, not the landing."""

from __future__ import annotations

import numpy as np

from jumpgen.dynamics.feasibility import flight_samples


def test_the_flight_ends_at_the_touchdown() -> None:
    t = np.arange(10) * 0.1
    loaded = np.zeros((10, 2), dtype=bool)
    loaded[:3] = True  # ground to 0.2 s
    loaded[6:] = True  # landed from 0.6 s
    without = flight_samples(loaded[:6])
    assert without.tolist() == [False] * 3 + [True] * 3
    # without a touchdown the last loaded sample ends the ground: no flight is found
    assert not flight_samples(loaded).any()
    landed = flight_samples(loaded, t, touchdown_s=0.6)
    assert landed.tolist() == [False] * 3 + [True] * 3 + [False] * 4
    # the ground-phase caps and the take-off heights come from before the flight only
    assert not (landed & loaded.any(axis=1)).any()
