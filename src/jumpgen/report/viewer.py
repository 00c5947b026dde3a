"""``jumpgen view``: the planned and simulated motions of a results folder in a browser (viser).

Drawn from the saved files only, like the report. The robot is drawn from its own model file
(the copy in ``robot/``): each visible MuJoCo geom (meshes and primitives) becomes one mesh,
fixed to a frame per body whose pose follows the motion (MuJoCo's forward kinematics of the
saved ``qpos``). The simulated robot is solid; the planned one is a ghost, overlaid or beside
it. The GUI has a timeline slider, play/pause, the speed, the scenario and the layout; the
timeline names the phase at the current time; the ground reaction force of every contact
sphere is an arrow (1 m per 1000 N), the simulated COM path a line, and the scenario's
measured numbers sit beside it. The server binds to 127.0.0.1 unless a host is given.
"""

from __future__ import annotations

import logging
import threading
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
import numpy.typing as npt
import trimesh

from jumpgen.errors import ResultsError
from jumpgen.report.kinematics import qpos_rows
from jumpgen.report.load import Results, ScenarioData, load_results
from jumpgen.report.palette import scenario_label
from jumpgen.report.verdict import scenario_verdict
from jumpgen.results.schema import site_force_columns
from jumpgen.robot import robot_from_spec

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
LOOPBACK = "127.0.0.1"
FORCE_M_PER_N = 1e-3
"""Arrow length per newton of ground reaction force [m/N]."""
BESIDE_Y_M = 0.8
"""How far the planned robot stands beside the simulated one in the side-by-side layout [m]."""
GHOST_OPACITY = 0.35
SPEEDS = ("0.1", "0.25", "0.5", "1.0")


@dataclass(frozen=True)
class ScenarioMotion:
    """One scenario's motions on the viewer's time axis.

    Attributes:
        key: Scenario key.
        t_sim: Time of the simulated samples [s], from the motion's start.
        qpos_sim: MuJoCo qpos of the simulation, (n, nq).
        t_plan: Time of the planned samples [s].
        qpos_plan: MuJoCo qpos of the plan, (m, nq).
        grf_n: Simulated floor force per contact sphere, world (x, z) [N], (n, spheres, 2).
        com_m: Simulated COM path (x, 0, z) [m], (n, 3).
        phases: (start [s], name) of each planned phase, in order.
        numbers: The scenario's measured numbers, as text lines.
    """

    key: str
    t_sim: FloatArray
    qpos_sim: FloatArray
    t_plan: FloatArray
    qpos_plan: FloatArray
    grf_n: FloatArray
    com_m: FloatArray
    phases: tuple[tuple[float, str], ...]
    numbers: tuple[str, ...]

    @property
    def duration_s(self) -> float:
        """The longer of the two motions [s]."""
        return float(max(self.t_sim[-1], self.t_plan[-1]))

    def phase_at(self, t: float) -> str:
        """The planned phase at time `t` (after the last one: ``end``)."""
        name = self.phases[0][1] if self.phases else "-"
        for start, phase in self.phases:
            if t >= start:
                name = phase
        return name


def _numbers(s: ScenarioData) -> tuple[str, ...]:
    m = s.metrics
    h = m.get("jump_height_m")
    peaks = m.get("peak_power_w", {}) or {}
    verdict = scenario_verdict(m, s.plan)
    lines = [
        f"status: {verdict.headline}",
        *(f"broken: {text}" for text in verdict.limits),
        "jump height: " + ("-" if h is None else f"{h:.3f} m"),
        "peak power [W]: "
        + ", ".join(f"{r} {v:.0f}" for r, v in peaks.items() if isinstance(v, int | float)),
    ]
    return tuple(lines)


def scenario_motion(model: mujoco.MjModel, s: ScenarioData, sites: Sequence[str]) -> ScenarioMotion:
    """The viewer's motion of one loaded scenario."""
    t_sim = np.asarray(s.sim["t"], dtype=float)
    grf = np.stack(
        [
            np.column_stack([np.asarray(s.sim.get(c, np.zeros_like(t_sim))) for c in cols])
            for cols in (site_force_columns(site) for site in sites)
        ],
        axis=1,
    )
    com = np.column_stack([s.sim["com_x"], np.zeros_like(t_sim), s.sim["com_z"]])
    refs = s.references
    names = np.asarray(refs["phase"]).astype(str)
    t_ref = np.asarray(refs["t"], dtype=float)
    starts = [0, *(k for k in range(1, len(names)) if names[k] != names[k - 1])]
    phases = [(float(t_ref[k]), str(names[k])) for k in starts]
    takeoff = s.plan.get("takeoff_time_s")
    if isinstance(takeoff, int | float):
        phases.append((float(takeoff), "flight"))
    return ScenarioMotion(
        key=s.key,
        t_sim=t_sim,
        qpos_sim=qpos_rows(model, s.sim),
        t_plan=np.asarray(s.trajectory["t"], dtype=float),
        qpos_plan=qpos_rows(model, s.trajectory, prefix=""),
        grf_n=grf,
        com_m=com,
        phases=tuple(phases),
        numbers=_numbers(s),
    )


def _geom_mesh(model: mujoco.MjModel, g: int) -> trimesh.Trimesh | None:
    """A geom as a mesh in its own frame (None for planes and unknown types)."""
    kind, size = model.geom_type[g], model.geom_size[g]
    if kind == mujoco.mjtGeom.mjGEOM_MESH:
        m = int(model.geom_dataid[g])
        v0, nv = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
        f0, nf = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
        return trimesh.Trimesh(model.mesh_vert[v0 : v0 + nv], model.mesh_face[f0 : f0 + nf])
    mesh: trimesh.Trimesh
    if kind == mujoco.mjtGeom.mjGEOM_BOX:
        mesh = trimesh.creation.box(extents=2 * size)
    elif kind == mujoco.mjtGeom.mjGEOM_SPHERE:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=size[0])
    elif kind == mujoco.mjtGeom.mjGEOM_CAPSULE:
        mesh = trimesh.creation.capsule(height=2 * size[1], radius=size[0])
    elif kind == mujoco.mjtGeom.mjGEOM_CYLINDER:
        mesh = trimesh.creation.cylinder(radius=size[0], height=2 * size[1])
    elif kind == mujoco.mjtGeom.mjGEOM_ELLIPSOID:
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
        mesh.apply_scale(size)
    else:
        return None
    return mesh


def visible_geoms(model: mujoco.MjModel) -> list[int]:
    """The robot's geoms to draw: on a body (not the world), in a visible group (< 3)."""
    return [g for g in range(model.ngeom) if model.geom_bodyid[g] != 0 and model.geom_group[g] < 3]


@dataclass
class ViewedResults:
    """One results folder in the viewer: its robot model, motions and scene frames.

    Attributes:
        name: Shown in the robot menu (robot name and folder).
        model: The robot's MuJoCo model (from the folder's robot copy).
        data: Its data, for the forward kinematics of the shown poses.
        sites: The contact spheres' sites.
        motions: Scenario key -> its motions.
        frames: ``"sim"`` / ``"plan"`` -> body id -> the scene frame the body's meshes hang on.
    """

    name: str
    model: mujoco.MjModel
    data: mujoco.MjData
    sites: tuple[str, ...]
    motions: dict[str, ScenarioMotion]
    frames: dict[str, dict[int, Any]]


def _viewed(folder: Path) -> ViewedResults:
    res: Results = load_results(Path(folder), writable=False)
    if not res.scenarios:
        raise ResultsError(f"{folder}: no scenario with a recorded simulation to view")
    model = robot_from_spec(res.spec).mj_model
    sites = contact_sites(res)
    motions = {k: scenario_motion(model, s, sites) for k, s in res.scenarios.items()}
    name = f"{res.spec.name} ({Path(folder).name})"
    return ViewedResults(name, model, mujoco.MjData(model), sites, motions, {})


class JumpViewer:
    """A viser server showing one or more results folders (one robot menu entry each).

    Args:
        folders: Results folders written by ``reproduce`` or ``run`` (one, or a list).
        host: Address to bind (default loopback only).
        port: Port (0: any free one).
        scenario: Scenario key to show first (default: the first).
        start_s: Timeline position to show first [s].
    """

    def __init__(
        self,
        folders: Path | Sequence[Path],
        host: str = LOOPBACK,
        port: int = 8080,
        scenario: str | None = None,
        start_s: float = 0.0,
    ) -> None:
        import viser

        paths = [folders] if isinstance(folders, str | Path) else list(folders)
        self.results = [_viewed(Path(f)) for f in paths]
        self.current = 0
        motions = self.results[0].motions
        self.key = scenario if scenario in motions else next(iter(motions))
        self.server = viser.ViserServer(host=host, port=port, verbose=False)
        self.host, self.port = host, int(self.server.get_port())
        self._playing = False
        self._stop = threading.Event()
        self._com_key: tuple[int, str] | None = None
        self._build_scene()
        self._build_gui(start_s)
        self.set_time(start_s)
        self._thread = threading.Thread(target=self._play_loop, daemon=True)
        self._thread.start()

    @property
    def shown(self) -> ViewedResults:
        """The results folder shown now."""
        return self.results[self.current]

    @property
    def motions(self) -> dict[str, ScenarioMotion]:
        """The shown folder's scenarios."""
        return self.shown.motions

    # the scene -----------------------------------------------------------------------------
    def _build_scene(self) -> None:
        scene = self.server.scene
        scene.set_up_direction("+z")
        # the paper's side view: from the robot's right, at hip height
        self.server.initial_camera.position = (0.4, -3.2, 1.1)
        self.server.initial_camera.look_at = (0.0, 0.0, 0.85)
        scene.add_grid("/floor", width=6.0, height=6.0, plane="xy", cell_size=0.25)
        for i, viewed in enumerate(self.results):
            model = viewed.model
            viewed.frames = {"sim": {}, "plan": {}}
            for layer, opacity in (("sim", 1.0), ("plan", GHOST_OPACITY)):
                for g in visible_geoms(model):
                    mesh = _geom_mesh(model, g)
                    if mesh is None:
                        continue
                    b = int(model.geom_bodyid[g])
                    frames = viewed.frames[layer]
                    if b not in frames:
                        frames[b] = scene.add_frame(f"/r{i}/{layer}/b{b}", show_axes=False)
                    mat = int(model.geom_matid[g])
                    rgba = model.geom_rgba[g] if mat < 0 else model.mat_rgba[mat]
                    scene.add_mesh_simple(
                        f"/r{i}/{layer}/b{b}/g{g}",
                        vertices=np.asarray(mesh.vertices, dtype=np.float32),
                        faces=np.asarray(mesh.faces, dtype=np.uint32),
                        color=np.round(255 * rgba[:3]).astype(np.uint8),
                        opacity=opacity,
                        position=tuple(model.geom_pos[g]),
                        wxyz=tuple(model.geom_quat[g]),
                    )

    def _build_gui(self, start_s: float) -> None:
        gui = self.server.gui
        motion = self.motions[self.key]
        self.numbers = gui.add_markdown("")
        self.phase_text = gui.add_markdown("")
        self.slider = gui.add_slider(
            "time [s]", min=0.0, max=motion.duration_s, step=0.001, initial_value=start_s
        )
        self.play = gui.add_checkbox("play", initial_value=False)
        self.speed = gui.add_dropdown("speed", SPEEDS, initial_value="0.25")
        self.robot_choice = gui.add_dropdown(
            "robot", tuple(r.name for r in self.results), initial_value=self.shown.name
        )
        self.choice = gui.add_dropdown("scenario", tuple(self.motions), initial_value=self.key)
        self.layout = gui.add_dropdown(
            "plan ghost", ("overlaid", "beside", "hidden"), initial_value="overlaid"
        )
        self.slider.on_update(lambda _: self.set_time(self.slider.value))
        self.play.on_update(lambda _: setattr(self, "_playing", bool(self.play.value)))
        self.robot_choice.on_update(lambda _: self.show_robot(str(self.robot_choice.value)))
        self.choice.on_update(lambda _: self.show(str(self.choice.value)))
        self.layout.on_update(lambda _: self.set_time(self.slider.value))

    # updates ------------------------------------------------------------------------------
    def show_robot(self, name: str) -> None:
        """Switch to another results folder (its robot and its scenarios)."""
        names = [r.name for r in self.results]
        if name not in names:
            raise ResultsError(f"no results {name!r} here; shown: {', '.join(names)}")
        self.current = names.index(name)
        self.choice.options = tuple(self.motions)
        key = self.key if self.key in self.motions else next(iter(self.motions))
        self.choice.value = key  # type: ignore[misc]
        self.show(key)

    def show(self, key: str) -> None:
        """Switch to another scenario (its time axis, path and numbers)."""
        if key not in self.motions:
            raise ResultsError(f"no scenario {key!r} here; scenarios: {', '.join(self.motions)}")
        self.key = key
        self.slider.max = self.motions[key].duration_s
        self.set_time(min(float(self.slider.value), self.motions[key].duration_s))

    def _body_poses(self, qpos: FloatArray) -> tuple[FloatArray, FloatArray]:
        model, data = self.shown.model, self.shown.data
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        return data.xpos.copy(), data.xquat.copy()

    def set_time(self, t: float) -> None:
        """Show both motions at time `t` [s] (each at its last sample at or before `t`)."""
        m = self.motions[self.key]
        i = int(np.clip(np.searchsorted(m.t_sim, t, side="right") - 1, 0, len(m.t_sim) - 1))
        j = int(np.clip(np.searchsorted(m.t_plan, t, side="right") - 1, 0, len(m.t_plan) - 1))
        shift = {"overlaid": 0.0, "beside": BESIDE_Y_M}.get(str(self.layout.value))
        for k, viewed in enumerate(self.results):
            if k != self.current:
                for frames in viewed.frames.values():
                    for frame in frames.values():
                        frame.visible = False
        for layer, qpos, dy in (("sim", m.qpos_sim[i], 0.0), ("plan", m.qpos_plan[j], shift)):
            pos, quat = self._body_poses(qpos)
            for b, frame in self.shown.frames[layer].items():
                frame.visible = dy is not None
                frame.position = tuple(pos[b] + np.array([0.0, dy or 0.0, 0.0]))
                frame.wxyz = tuple(quat[b])
            if layer == "sim":  # the data holds the simulated pose now
                self._draw_forces(m, i)
        self.numbers.content = f"**{self.shown.name}: {scenario_label(m.key)}**  \n" + "  \n".join(
            m.numbers
        )
        self.phase_text.content = f"t = {t:.3f} s, phase: **{m.phase_at(t)}**"

    def _draw_forces(self, m: ScenarioMotion, i: int) -> None:
        """The force arrows of sample `i` (the shown data at its simulated pose) and the path."""
        model = self.shown.model
        ids = [model.site(s).id for s in self.shown.sites]
        start = np.array([self.shown.data.site_xpos[k] for k in ids])
        start[:, 2] = 0.0
        force = m.grf_n[i]
        end = start + FORCE_M_PER_N * np.column_stack([force[:, 0], 0 * force[:, 0], force[:, 1]])
        segments = np.stack([start, end], axis=1).astype(np.float32)
        self.server.scene.add_line_segments(
            "/forces",
            points=segments,
            colors=np.array([220, 30, 30], dtype=np.uint8),
            thickness=4.0,
            thickness_units="screen",
        )
        if self._com_key != (self.current, m.key):
            path = m.com_m[:: max(1, len(m.com_m) // 400)].astype(np.float32)
            self.server.scene.add_spline_catmull_rom(
                "/com_path",
                points=path,
                color=(30, 90, 220),
                thickness=2.0,
                thickness_units="screen",
            )
            self._com_key = (self.current, m.key)

    def _play_loop(self) -> None:
        last = time.monotonic()
        while not self._stop.is_set():
            time.sleep(1 / 30)
            now = time.monotonic()
            if self._playing:
                m = self.motions[self.key]
                t = float(self.slider.value) + (now - last) * float(self.speed.value)
                self.slider.value = 0.0 if t > m.duration_s else t  # type: ignore[misc]
            last = now

    def stop(self) -> None:
        """Stop the playback thread and the server."""
        self._stop.set()
        self.server.stop()


def contact_sites(res: Results) -> tuple[str, ...]:
    """The contact spheres' sites of a results folder's robot (left and right toe and heel)."""
    return tuple(getattr(res.spec.sites[k], s) for k in ("toe", "heel") for s in ("left", "right"))


def motions_of(folder: Path) -> Mapping[str, ScenarioMotion]:
    """The viewer's motions of a results folder (no server; for checks and tests)."""
    return _viewed(Path(folder)).motions
