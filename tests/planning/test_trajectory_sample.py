"""`sample` (one shared evaluation per trajectory) equals separate `pos`/`vel`/`acc` calls."""

import numpy as np
import pytest

from jumpgen.planning.scenarios import Scenario

NAMES = ("com_x", "com_z", "L_y", "shoulder", "elbow", "foot_pitch")


@pytest.mark.parametrize("scenario", list(Scenario))
@pytest.mark.parametrize("name", NAMES)
def test_sample_equals_separate_calls(refs_all, scenario, name):
    traj = getattr(refs_all[1][scenario], name)
    ts = np.linspace(traj.t_start - 0.2, traj.t_end + 0.2, 901)
    s = traj.sample(ts)
    np.testing.assert_allclose(s.pos, traj.pos(ts), rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.vel, traj.vel(ts), rtol=0, atol=1e-12)
    np.testing.assert_allclose(s.acc, traj.acc(ts), rtol=0, atol=1e-12)
    assert np.all(s.vel[ts > traj.t_end] == 0.0) and np.all(s.acc[ts > traj.t_end] == 0.0)
