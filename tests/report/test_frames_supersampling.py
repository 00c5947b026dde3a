"""The report's frames are drawn supersampled (`jumpgen.report.frames.SUPERSAMPLING` times) and
averaged down: the size asked for, anti-aliased as MuJoCo's own 4x MSAA draws them."""

from __future__ import annotations

import mujoco
import numpy as np

from jumpgen.report.frames import (
    CameraView,
    downsampled,
    open_renderer,
    render_pose,
)
from jumpgen.robot import Robot


def test_downsampled_is_the_rounded_mean_of_each_block() -> None:
    image = np.random.default_rng(7).integers(0, 256, size=(36, 30, 3), dtype=np.uint8)
    blocks = image.reshape(18, 2, 15, 2, 3).astype(int).sum(axis=(1, 3))
    assert np.array_equal(downsampled(image, 2), (blocks + 2) // 4)
    assert downsampled(image, 2).dtype == np.uint8


def test_a_frame_is_the_size_asked_and_drawn_as_with_msaa(robot: Robot) -> None:
    """The same pose drawn by `render_pose` and by a plain renderer with the model's 4x MSAA."""
    model = robot.mj_model
    assert model.vis.quality.offsamples == 4  # the reference: MuJoCo's MSAA of the MJCF
    view = CameraView(lookat=(0.0, 0.0, 0.9), distance_m=2.5)
    data = mujoco.MjData(model)
    qpos = model.qpos0.copy()
    qpos[2] = 1.0  # the base above the floor: the whole robot in view
    with open_renderer(model, 160, 200) as renderer:
        frame = render_pose(renderer, data, qpos, view)
    assert frame.shape == (200, 160, 3) and frame.dtype == np.uint8
    assert model.vis.quality.offsamples == 4  # the caller's model is not changed
    plain = mujoco.Renderer(model, 200, 160)
    try:
        data.qpos[:] = qpos
        mujoco.mj_forward(model, data)
        plain.update_scene(data, camera=view.mjv_camera())
        plain.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
        msaa = plain.render().copy()
    finally:
        plain.close()
    diff = np.abs(frame.astype(int) - msaa.astype(int)).max(axis=2)
    robot_pixels = (np.abs(msaa.astype(int) - msaa[0, 0].astype(int)).max(axis=2) > 30).sum()
    assert robot_pixels > 500  # the robot is in the picture
    assert (diff > 16).mean() < 0.02  # only edge pixels differ
    # and only a little: anti-aliased as MSAA is (this pose: none by more than 64 of 255;
    # the same pose without any anti-aliasing differs by more than 64 in 0.39 % of them)
    assert (diff > 64).mean() < 0.001
