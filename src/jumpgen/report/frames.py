"""MuJoCo offscreen frames of saved motions, with the ground reaction forces as red arrows."""

from __future__ import annotations

import copy
import importlib
import logging
import os

os.environ.setdefault("MUJOCO_GL", "egl")

from collections.abc import Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass

import mujoco
import numpy as np
import numpy.typing as npt
import PIL.Image

from jumpgen import check_gl_backend
from jumpgen.errors import ResultsError
from jumpgen.results.schema import site_force_columns

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
Image = npt.NDArray[np.uint8]
FORCE_SCALE_M_PER_N = 0.002
"""Arrow length per newton: 1 m per 500 N."""
MAX_ARROW_M = 0.8
"""Longer arrows (force spikes) are clipped to this length."""
MIN_FORCE_N = 2.0
ARROW_WIDTH_M = 0.012
ARROW_TOWARDS_CAMERA_M = 0.1
"""Arrows are drawn this far in front of the sphere (towards the side camera at −y)."""
ARROW_RGBA = np.array([0.9, 0.05, 0.05, 1.0], dtype=np.float32)
SUPERSAMPLING = 2
"""Frames are drawn at this many times their width and height without MSAA and averaged
down (`downsampled`): anti-aliased with 4 samples a pixel, as by MuJoCo's default 4× MSAA,
at under half its CPU time on the software renderer (Mesa llvmpipe)."""


@dataclass(frozen=True)
class CameraView:
    """A side view tracking nothing: fixed for a whole scenario, so heights compare.

    Attributes:
        lookat: World point the camera looks at [m].
        distance_m: Distance from the point [m].
        azimuth_deg: 90 looks along +y (from the robot's right side).
        elevation_deg: Camera elevation [deg].
    """

    lookat: tuple[float, float, float]
    distance_m: float = 3.0
    azimuth_deg: float = 90.0
    elevation_deg: float = -3.0

    def mjv_camera(self) -> mujoco.MjvCamera:
        """Return the view as a free MuJoCo camera."""
        cam = mujoco.MjvCamera()
        cam.type = mujoco.mjtCamera.mjCAMERA_FREE
        cam.lookat[:] = self.lookat
        cam.distance = self.distance_m
        cam.azimuth = self.azimuth_deg
        cam.elevation = self.elevation_deg
        return cam


def side_view(base_x: FloatArray, height_m: float = 1.0) -> CameraView:
    """Return a side view centred on the mean base x of a motion at a fixed height."""
    return CameraView(lookat=(float(np.mean(base_x)), 0.0, height_m))


@dataclass(frozen=True)
class ContactForces:
    """Per-sphere ground reaction forces of one instant.

    Attributes:
        sites: Contact-sphere centre sites.
        fx_n: Forward force on each sphere [N].
        fz_n: Vertical force on each sphere [N].
    """

    sites: tuple[str, ...]
    fx_n: tuple[float, ...]
    fz_n: tuple[float, ...]


def contact_forces(sim: Mapping[str, np.ndarray], row: int, sites: Sequence[str]) -> ContactForces:
    """Return the sphere forces of one sim.csv row (0 for spheres without columns)."""

    def col(name: str) -> float:
        return float(sim[name][row]) if name in sim else 0.0

    columns = [site_force_columns(s) for s in sites]
    return ContactForces(
        tuple(sites),
        tuple(col(fx) for fx, _ in columns),
        tuple(col(fz) for _, fz in columns),
    )


def _select_gl_backend() -> None:
    """Make MuJoCo's renderer use the ``MUJOCO_GL`` backend set now.

    MuJoCo picks its GL backend when it is first imported; the robot layer imports it before
    this module can set ``MUJOCO_GL=egl`` (the headless default). If the backend MuJoCo saw
    differs from the current ``MUJOCO_GL``, its backend module is re-evaluated.
    """
    from mujoco.rendering.classic import gl_context

    wanted = os.environ.get("MUJOCO_GL", "").lower().strip()
    if getattr(gl_context, "_MUJOCO_GL", wanted) != wanted:
        logger.debug("switching the MuJoCo GL backend to %s", wanted)
        importlib.reload(gl_context)


def _supersampled_model(model: mujoco.MjModel, width: int, height: int) -> mujoco.MjModel:
    """A copy of `model` whose offscreen buffer is the supersampled frame, without MSAA."""
    drawn = copy.copy(model)  # MuJoCo copies the whole model
    drawn.vis.quality.offsamples = 0
    drawn.vis.global_.offwidth = SUPERSAMPLING * width
    drawn.vis.global_.offheight = SUPERSAMPLING * height
    return drawn


def downsampled(image: Image, factor: int = SUPERSAMPLING) -> Image:
    """Each `factor` × `factor` block of pixels averaged into one, rounded (Pillow's `reduce`)."""
    return np.asarray(PIL.Image.fromarray(image).reduce(factor), dtype=np.uint8)


@contextmanager
def open_renderer(model: mujoco.MjModel, width: int, height: int) -> Iterator[mujoco.Renderer]:
    """Yield an offscreen renderer of frames of `width` × `height` [px] (closed afterwards).

    It draws at `SUPERSAMPLING` times the size, on a copy of `model` with its own offscreen
    buffer; `render_pose` returns the frame at its size.

    Raises:
        ResultsError: No GL is available or the renderer cannot be opened.
    """
    check_gl_backend()
    try:
        _select_gl_backend()
        drawn = _supersampled_model(model, width, height)
        renderer = mujoco.Renderer(drawn, SUPERSAMPLING * height, SUPERSAMPLING * width)
    except Exception as exc:  # mujoco raises ValueError / RuntimeError / FatalError
        raise ResultsError(
            f"cannot open the MuJoCo offscreen renderer "
            f"(MUJOCO_GL={os.environ.get('MUJOCO_GL')}): {exc}"
        ) from None
    try:
        yield renderer
    finally:
        renderer.close()


def _add_arrow(scene: mujoco.MjvScene, start: FloatArray, end: FloatArray) -> None:
    if scene.ngeom >= scene.maxgeom:
        return
    geom = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(
        geom, mujoco.mjtGeom.mjGEOM_ARROW, np.zeros(3), np.zeros(3), np.zeros(9), ARROW_RGBA
    )
    mujoco.mjv_connector(geom, mujoco.mjtGeom.mjGEOM_ARROW, ARROW_WIDTH_M, start, end)
    scene.ngeom += 1


def add_force_arrows(
    scene: mujoco.MjvScene,
    model: mujoco.MjModel,
    data: mujoco.MjData,
    forces: ContactForces,
    radius_m: float,
) -> None:
    """Add one red arrow per loaded sphere, from its bottom point along the force."""
    for site, fx, fz in zip(forces.sites, forces.fx_n, forces.fz_n, strict=True):
        if np.hypot(fx, fz) < MIN_FORCE_N:
            continue
        start = data.site_xpos[model.site(site).id].copy()
        start[2] -= radius_m
        start[1] -= ARROW_TOWARDS_CAMERA_M
        arrow = FORCE_SCALE_M_PER_N * np.array([fx, 0.0, fz])
        length = float(np.linalg.norm(arrow))
        end = start + arrow * min(1.0, MAX_ARROW_M / length)
        _add_arrow(scene, start, end)


def render_pose(
    renderer: mujoco.Renderer,
    data: mujoco.MjData,
    qpos: FloatArray,
    view: CameraView,
    forces: ContactForces | None = None,
    radius_m: float = 0.02,
) -> Image:
    """Render one pose (shadows off for speed) and return the RGB image (h, w, 3).

    Args:
        renderer: A renderer of `open_renderer` (of the model of ``data``).
        data: Scratch data of the model.
        qpos: MuJoCo qpos of the pose.
        view: The camera.
        forces: Ground reaction forces drawn as arrows (none if None).
        radius_m: Contact sphere radius (arrows start at the sphere bottom) [m].
    """
    model = renderer.model
    data.qpos[:] = qpos
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    renderer.update_scene(data, camera=view.mjv_camera())
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
    if forces is not None:
        add_force_arrows(renderer.scene, model, data, forces, radius_m)
    return downsampled(np.asarray(renderer.render(), dtype=np.uint8), SUPERSAMPLING)
