"""``jumpgen view``: the planned and simulated motions of a results folder in a browser (viser).

Drawn from the saved files only, like the report. The robot is drawn from its own model file
(the copy in ``robot/``): each visible MuJoCo geom (meshes and primitives) becomes one mesh,
fixed to a frame per body whose pose follows the motion (MuJoCo's forward kinematics of the
saved ``qpos``). The simulated robot is solid; the planned one is a ghost, overlaid or beside
it. The GUI has a timeline slider, play/pause, the speed, the scenario and the layout; the
timeline names the phase at the current time; the ground reaction force of every contact
sphere is an arrow (1 m per 1000 N), the simulated COM path a line, and the scenario's
measured numbers sit beside it. A simulated landing is shown to the run's end: the phases as
simulated (the planned landing retimed to the measured touchdown), the plan's ghost through
its planned landing (its COM path from the plan's poses), and the landing's events on the
timeline (touchdown, standing still, then landed, or where it fell) with their times. A
folder written by ``jumpgen plan`` (no simulation) shows the plan alone: the planned robot,
its phases, planned forces and COM path. The camera frames the shown robot from its standing
height. The server binds to 127.0.0.1 unless a host is given;
the host is resolved and tried (a bounded wait) before the server starts.
"""

from __future__ import annotations

import ipaddress
import logging
import math
import socket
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

from jumpgen.errors import JumpgenError, ResultsError
from jumpgen.report.kinematics import com_positions, qpos_rows
from jumpgen.report.load import (
    PlanOnly,
    Results,
    ScenarioData,
    is_plan_only,
    load_plan_only,
    load_results,
    plan_spans,
    planned_touchdown_s,
)
from jumpgen.report.methods import METHOD_LABELS, expand_methods, method_label
from jumpgen.report.palette import scenario_label
from jumpgen.report.verdict import scenario_verdict
from jumpgen.results.schema import site_force_columns
from jumpgen.robot import robot_from_spec

logger = logging.getLogger(__name__)

FloatArray = npt.NDArray[np.float64]
LOOPBACK = "127.0.0.1"
FORCE_M_PER_N = 1e-3
"""Arrow length per newton of ground reaction force [m/N]."""
BESIDE_PER_HEIGHT = 0.6
"""How far the planned robot stands beside the simulated one (along -x, so beside it in the
side view) in the side-by-side layout, per metre of the robot's standing height [m/m]."""
GHOST_OPACITY = 0.35
SPEEDS = ("0.1", "0.25", "0.5", "1.0")
CAMERA_FOV_RAD = math.radians(50.0)
"""Vertical field of view of the camera [rad]."""
FRAME_SPAN_PER_HEIGHT = 1.6
"""Vertical extent of the scene the camera frames at the robot, per metre of its standing
height [m/m]: the robot fills about 1/1.6 of the picture's height, with room for the jump."""
FRAME_CENTRE_PER_HEIGHT = 0.6
"""Height of the framed centre above the floor, per metre of standing height [m/m]."""
CAMERA_SIDE = np.array([0.125, -1.0, 0.1])
"""Direction from the framed centre to the camera (the robot's right side, a little in front
and above), scaled by the framing distance."""
RESOLVE_TIMEOUT_S = 5.0
"""Longest wait for the host name to resolve before the viewer refuses it [s]."""
PORT_MAX = 65535


class ViewerError(JumpgenError):
    """A viewer setting (host, port, scenario, start time) is refused.

    Args:
        setting: The `JumpViewer` argument, e.g. ``host``.
        value: The value given.
        reason: What is wrong, and what is allowed.
    """

    def __init__(self, setting: str, value: Any, reason: str) -> None:
        self.setting = setting
        self.value = value
        self.reason = reason
        super().__init__(f"{setting} {value!r}: {reason}")


@dataclass(frozen=True)
class ScenarioMotion:
    """One scenario's motions on the viewer's time axis.

    Attributes:
        key: Scenario key.
        t_plan: Time of the planned samples [s], from the motion's start.
        qpos_plan: MuJoCo qpos of the plan, (m, nq).
        plan_grf_n: Planned floor force per contact sphere, world (x, z) [N], (m, spheres, 2).
        plan_com_m: Planned COM path (x, 0, z) [m], (k, 3).
        phases: (start [s], name) of each planned phase, in order.
        numbers: The scenario's measured numbers (or the plan's), as text lines.
        t_sim: Time of the simulated samples [s]; None for a plan alone (``jumpgen plan``).
        qpos_sim: MuJoCo qpos of the simulation, (n, nq); None for a plan alone.
        grf_n: Simulated floor force per contact sphere, world (x, z) [N], (n, spheres, 2);
            None for a plan alone.
        com_m: Simulated COM path (x, 0, z) [m], (n, 3); None for a plan alone.
        events: (time [s], what) of the simulated landing, in order: the touchdown, the
            standstill's start (landed), the run's end with its status (none without a
            simulated landing).
    """

    key: str
    t_plan: FloatArray
    qpos_plan: FloatArray
    plan_grf_n: FloatArray
    plan_com_m: FloatArray
    phases: tuple[tuple[float, str], ...]
    numbers: tuple[str, ...]
    t_sim: FloatArray | None = None
    qpos_sim: FloatArray | None = None
    grf_n: FloatArray | None = None
    com_m: FloatArray | None = None
    events: tuple[tuple[float, str], ...] = ()

    @property
    def simulated(self) -> bool:
        """Whether the folder holds a simulation of this scenario (not a plan alone)."""
        return self.t_sim is not None

    @property
    def duration_s(self) -> float:
        """The longer of the two motions (the plan's alone without a simulation) [s]."""
        end = float(self.t_plan[-1])
        return end if self.t_sim is None else max(end, float(self.t_sim[-1]))

    def phase_at(self, t: float) -> str:
        """The planned phase at time `t` (after the last one: ``end``)."""
        name = self.phases[0][1] if self.phases else "-"
        for start, phase in self.phases:
            if t >= start:
                name = phase
        return name

    def event_at(self, t: float) -> str | None:
        """The last landing event at or before time `t` with its time, None before any."""
        passed = [f"{what} at {at:.3f} s" for at, what in self.events if t >= at - 1e-9]
        return passed[-1] if passed else None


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
    events = s.landing
    if events is not None:
        still = "" if events.still_s is None else f", standing still from {events.still_s:.3f} s"
        lines.append(
            f"landing: touchdown {events.touchdown_s:.3f} s{still}, {events.status} at "
            f"{events.end_s:.3f} s ({m.get('status_reason', '-')})"
        )
    return tuple(lines)


def _events(s: ScenarioData) -> tuple[tuple[float, str], ...]:
    """The simulated landing's events (`ScenarioMotion.events`)."""
    e = s.landing
    if e is None:
        return ()
    still = () if e.still_s is None else ((e.still_s, "standing still"),)
    return ((e.touchdown_s, "touchdown"), *still, (e.end_s, e.status))


def _plan_numbers(plan: Mapping[str, Any]) -> tuple[str, ...]:
    """The text lines of a plan alone: that there is no simulation, and the plan's numbers."""
    height = plan.get("planned_jump_height_m")
    takeoff = plan.get("takeoff_time_s")
    vz = (plan.get("takeoff_velocity_mps") or {}).get("z")
    dyn = plan.get("dynamics") or {}
    kinds = list(dict.fromkeys(str(v.get("kind")) for v in dyn.get("violations", ())))
    if dyn.get("feasible") is True:
        verdict = "feasible"
    elif dyn.get("feasible") is False:
        verdict = f"infeasible ({', '.join(kinds) or 'no violation listed'})"
    else:
        verdict = "-"
    return (
        "plan only: no simulation in this folder (jumpgen plan; jumpgen run simulates it)",
        "planned jump height: " + ("-" if height is None else f"{height:.3f} m"),
        "planned take-off: "
        + ("-" if takeoff is None else f"{takeoff:.3f} s")
        + ("" if vz is None else f", v_z {vz:.3f} m/s"),
        f"plan dynamics: {verdict}",
    )


def _phases(plan: Mapping[str, Any]) -> tuple[tuple[float, str], ...]:
    """(start [s], name) of each segment of the phase plan (plan.json ``phase_plan``)."""
    return tuple((span.start_s, span.phase) for span in plan_spans(plan))


def _scenario_phases(s: ScenarioData) -> tuple[tuple[float, str], ...]:
    """The planned phases; after a simulated landing the phases as simulated (its spans)."""
    if s.landing is None:
        return _phases(s.plan)
    return tuple((span.start_s, span.phase) for span in s.phase_spans)


def _plan_path(model: mujoco.MjModel, s: ScenarioData | PlanOnly) -> FloatArray:
    """The planned COM path: references.csv's, then for a planned landing the plan's own."""
    refs = _path(s.references)
    t = np.asarray(s.trajectory["t"], dtype=float)
    end = float(s.references["t"][-1]) if len(s.references["t"]) else math.inf
    past = t > end
    if planned_touchdown_s(s.plan) is None or not past.any():
        return refs
    com = com_positions(model, qpos_rows(model, s.trajectory, prefix="")[past])
    return np.vstack([refs, np.column_stack([com[:, 0], np.zeros(len(com)), com[:, 2]])])


def _forces(table: Mapping[str, Any], sites: Sequence[str]) -> FloatArray:
    """The (x, z) floor force on each contact sphere of a sim.csv or trajectory.csv [N]."""
    t = np.asarray(table["t"], dtype=float)
    return np.stack(
        [
            np.column_stack([np.asarray(table.get(c, np.zeros_like(t))) for c in cols])
            for cols in (site_force_columns(site) for site in sites)
        ],
        axis=1,
    )


def _path(table: Mapping[str, Any]) -> FloatArray:
    """The COM path (x, 0, z) of a sim.csv or references.csv [m]."""
    x = np.asarray(table["com_x"], dtype=float)
    return np.column_stack([x, np.zeros_like(x), np.asarray(table["com_z"], dtype=float)])


def scenario_motion(model: mujoco.MjModel, s: ScenarioData, sites: Sequence[str]) -> ScenarioMotion:
    """The viewer's motion of one loaded scenario."""
    return ScenarioMotion(
        key=s.key,
        t_plan=np.asarray(s.trajectory["t"], dtype=float),
        qpos_plan=qpos_rows(model, s.trajectory, prefix=""),
        plan_grf_n=_forces(s.trajectory, sites),
        plan_com_m=_plan_path(model, s),
        phases=_scenario_phases(s),
        numbers=_numbers(s),
        t_sim=np.asarray(s.sim["t"], dtype=float),
        qpos_sim=qpos_rows(model, s.sim),
        grf_n=_forces(s.sim, sites),
        com_m=_path(s.sim),
        events=_events(s),
    )


def plan_motion(model: mujoco.MjModel, p: PlanOnly, sites: Sequence[str]) -> ScenarioMotion:
    """The viewer's motion of a plan alone (a folder written by ``jumpgen plan``)."""
    return ScenarioMotion(
        key=p.key,
        t_plan=np.asarray(p.trajectory["t"], dtype=float),
        qpos_plan=qpos_rows(model, p.trajectory, prefix=""),
        plan_grf_n=_forces(p.trajectory, sites),
        plan_com_m=_plan_path(model, p),
        phases=_phases(p.plan),
        numbers=_plan_numbers(p.plan),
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
        frames: ``"sim"`` / ``"plan"`` -> body id -> the scene frame the body's meshes hang on
            (a plan alone has no ``"sim"`` frames).
        height_m: The robot's standing height (top of its highest geom in the stance) [m].
    """

    name: str
    model: mujoco.MjModel
    data: mujoco.MjData
    sites: tuple[str, ...]
    motions: dict[str, ScenarioMotion]
    frames: dict[str, dict[int, Any]]
    height_m: float

    @property
    def simulated(self) -> bool:
        """Whether the folder holds simulations (not a plan alone)."""
        return all(m.simulated for m in self.motions.values())


def _viewed(folder: Path) -> ViewedResults:
    folder = Path(folder)
    if is_plan_only(folder):
        plan = load_plan_only(folder)
        robot = robot_from_spec(plan.spec)
        sites = _spec_sites(plan.spec)
        motions = {plan.key: plan_motion(robot.mj_model, plan, sites)}
        name = f"{plan.spec.name} ({folder.name}, plan only)"
    else:
        res: Results = load_results(folder, writable=False)
        if not res.scenarios:
            raise ResultsError(f"{folder}: no scenario with a recorded simulation to view")
        robot = robot_from_spec(res.spec)
        sites = contact_sites(res)
        motions = {k: scenario_motion(robot.mj_model, s, sites) for k, s in res.scenarios.items()}
        name = f"{res.spec.name} ({folder.name})"
        if folder.name in METHOD_LABELS:  # a method's folder of a two-method run
            name = f"{res.spec.name} ({folder.parent.name}, {method_label(folder.name)})"
    model = robot.mj_model
    return ViewedResults(
        name, model, mujoco.MjData(model), sites, motions, {}, robot.standing_height_m
    )


def camera_view(height_m: float, x_m: float = 0.0) -> tuple[FloatArray, FloatArray]:
    """The camera's position and look-at point [m] that frame a robot of `height_m`.

    The camera looks at the robot standing at `x_m` from its right side, from the distance at
    which `FRAME_SPAN_PER_HEIGHT` times its height fills the vertical field of view
    (`CAMERA_FOV_RAD`).
    """
    centre = np.array([x_m, 0.0, FRAME_CENTRE_PER_HEIGHT * height_m])
    distance = 0.5 * FRAME_SPAN_PER_HEIGHT * height_m / math.tan(0.5 * CAMERA_FOV_RAD)
    return centre + distance * CAMERA_SIDE / np.linalg.norm(CAMERA_SIDE[:2]), centre


def check_port(port: int) -> int:
    """`port` as an int if it is one a server can listen on (0: any free one).

    Raises:
        ViewerError: Not an integer from 0 to 65535.
    """
    if (
        isinstance(port, bool)
        or not isinstance(port, int | np.integer)
        or not 0 <= port <= PORT_MAX
    ):
        raise ViewerError("port", port, f"not a TCP port; allowed 0 (any free one) to {PORT_MAX}")
    return int(port)


def host_addresses(host: str, timeout_s: float = RESOLVE_TIMEOUT_S) -> tuple[str, ...]:
    """The addresses `host` names, each checked to be one of this machine's (bindable).

    The name is resolved in a helper thread, waited for at most `timeout_s`; each address
    is then bound once, on a free port, and released.

    Raises:
        ViewerError: The host is empty, does not resolve (in time), or names an address that
            is not this machine's.
    """
    allowed = "give a name or address of this machine, e.g. 127.0.0.1 (this machine only)"
    if not isinstance(host, str) or not host.strip():
        raise ViewerError("host", host, f"empty; {allowed} or 0.0.0.0 (every interface)")
    found: list[Any] = []

    def resolve() -> None:
        try:
            found.append(socket.getaddrinfo(host, 0, type=socket.SOCK_STREAM))
        except (OSError, UnicodeError) as exc:
            found.append(exc)

    worker = threading.Thread(target=resolve, name="jumpgen-view-resolve", daemon=True)
    worker.start()
    worker.join(timeout_s)
    if not found:
        raise ViewerError("host", host, f"not resolved within {timeout_s:g} s; {allowed}")
    if isinstance(found[0], BaseException):
        reason = getattr(found[0], "strerror", None) or str(found[0])
        raise ViewerError("host", host, f"does not resolve ({reason}); {allowed}")
    infos = found[0]
    addresses = tuple(dict.fromkeys(str(info[4][0]) for info in infos))
    for info in infos:
        family, address = info[0], info[4]
        with socket.socket(family, socket.SOCK_STREAM) as probe:
            try:
                probe.bind((address[0], 0, *address[2:]))
            except OSError as exc:
                raise ViewerError(
                    "host", host, f"cannot listen on {address[0]} ({exc.strerror}); {allowed}"
                ) from None
    return addresses


def reach(addresses: Sequence[str]) -> str:
    """Who can open a server bound to `addresses`: ``loopback``, ``every`` or ``network``."""
    ips = [ipaddress.ip_address(a.split("%")[0]) for a in addresses]
    if all(ip.is_loopback for ip in ips):
        return "loopback"
    if any(ip.is_unspecified for ip in ips):
        return "every"
    return "network"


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

        port = check_port(port)
        self.addresses = host_addresses(host)
        paths = [folders] if isinstance(folders, str | Path) else list(folders)
        paths = expand_methods([Path(f) for f in paths])  # a two-method folder: both
        self.results = [_viewed(Path(f)) for f in paths]
        self.current = 0
        motions = self.results[0].motions
        if scenario is not None and scenario not in motions:
            held = ", ".join(k.replace("_", "-") for k in motions)  # as the command spells them
            raise ViewerError("scenario", scenario, f"not in {paths[0]}; it holds {held}")
        self.key = scenario if scenario is not None else next(iter(motions))
        duration = motions[self.key].duration_s
        if not (isinstance(start_s, int | float) and 0.0 <= start_s <= duration):
            raise ViewerError(
                "start_s",
                start_s,
                f"not a time of the motion; allowed 0 to {duration:.3f} s (the duration of "
                f"{scenario_label(self.key)} in {paths[0]})",
            )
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

    @property
    def url(self) -> str:
        """The viewer's address (an IPv6 host in brackets)."""
        host = f"[{self.host}]" if ":" in self.host else self.host
        return f"http://{host}:{self.port}"

    # the scene -----------------------------------------------------------------------------
    def frame_camera(self) -> None:
        """Aim the camera at the shown robot, framed to its height (new and open pages)."""
        viewed = self.shown
        motion = viewed.motions[self.key]
        position, look_at = camera_view(viewed.height_m, float(motion.qpos_plan[0, 0]))
        camera = self.server.initial_camera
        camera.fov = CAMERA_FOV_RAD
        camera.position = tuple(position)
        camera.look_at = tuple(look_at)
        for client in self.server.get_clients().values():
            client.camera.fov = CAMERA_FOV_RAD
            client.camera.position = tuple(position)
            client.camera.look_at = tuple(look_at)

    def _build_scene(self) -> None:
        scene = self.server.scene
        scene.set_up_direction("+z")
        # the paper's side view: from the robot's right, the robot filling the picture
        self.frame_camera()
        scene.add_grid("/floor", width=6.0, height=6.0, plane="xy", cell_size=0.25)
        for i, viewed in enumerate(self.results):
            model = viewed.model
            # a plan alone is the only robot: drawn solid
            layers = (
                (("sim", 1.0), ("plan", GHOST_OPACITY)) if viewed.simulated else (("plan", 1.0),)
            )
            viewed.frames = {layer: {} for layer, _ in layers}
            for layer, opacity in layers:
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
        self.layout.disabled = not motion.simulated  # a plan alone: nothing to ghost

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
        self.frame_camera()

    def show(self, key: str) -> None:
        """Switch to another scenario (its time axis, path and numbers)."""
        if key not in self.motions:
            raise ResultsError(f"no scenario {key!r} here; scenarios: {', '.join(self.motions)}")
        self.key = key
        self.layout.disabled = not self.motions[key].simulated  # a plan alone: nothing to ghost
        self.slider.max = self.motions[key].duration_s
        self.set_time(min(float(self.slider.value), self.motions[key].duration_s))

    def _body_poses(self, qpos: FloatArray) -> tuple[FloatArray, FloatArray]:
        model, data = self.shown.model, self.shown.data
        data.qpos[:] = qpos
        mujoco.mj_kinematics(model, data)
        return data.xpos.copy(), data.xquat.copy()

    def set_time(self, t: float) -> None:
        """Show both motions at time `t` [s] (each at its last sample at or before `t`).

        The forces and the COM path are the simulation's; a plan alone shows its own.
        """
        m = self.motions[self.key]
        j = _sample(m.t_plan, t)
        beside = -BESIDE_PER_HEIGHT * self.shown.height_m
        shift = {"overlaid": 0.0, "beside": beside}.get(str(self.layout.value))
        for k, viewed in enumerate(self.results):
            if k != self.current:
                for frames in viewed.frames.values():
                    for frame in frames.values():
                        frame.visible = False
        if m.qpos_sim is None or m.t_sim is None or m.grf_n is None or m.com_m is None:
            layers: list[tuple[str, FloatArray, float | None]] = [("plan", m.qpos_plan[j], 0.0)]
            forces, path = m.plan_grf_n[j], m.plan_com_m
        else:
            i = _sample(m.t_sim, t)
            layers = [("sim", m.qpos_sim[i], 0.0), ("plan", m.qpos_plan[j], shift)]
            forces, path = m.grf_n[i], m.com_m
        for layer, qpos, dx in layers:
            pos, quat = self._body_poses(qpos)
            for b, frame in self.shown.frames[layer].items():
                frame.visible = dx is not None
                frame.position = tuple(pos[b] + np.array([dx or 0.0, 0.0, 0.0]))
                frame.wxyz = tuple(quat[b])
            if layer == layers[0][0]:  # the data holds the pose the forces act on now
                self._draw_forces(m.key, forces, path)
        self.numbers.content = f"**{self.shown.name}: {scenario_label(m.key)}**  \n" + "  \n".join(
            m.numbers
        )
        event = m.event_at(t)
        self.phase_text.content = f"t = {t:.3f} s, phase: **{m.phase_at(t)}**" + (
            "" if event is None else f", {event}"
        )

    def _draw_forces(self, key: str, force: FloatArray, path_m: FloatArray) -> None:
        """The force arrows and the COM path of scenario `key`.

        Args:
            key: The scenario whose path is drawn.
            force: (x, z) floor force on each contact sphere [N], at the shown data's pose.
            path_m: The COM path (x, 0, z) [m].
        """
        model = self.shown.model
        ids = [model.site(s).id for s in self.shown.sites]
        start = np.array([self.shown.data.site_xpos[k] for k in ids])
        start[:, 2] = 0.0
        end = start + FORCE_M_PER_N * np.column_stack([force[:, 0], 0 * force[:, 0], force[:, 1]])
        segments = np.stack([start, end], axis=1).astype(np.float32)
        self.server.scene.add_line_segments(
            "/forces",
            points=segments,
            colors=np.array([220, 30, 30], dtype=np.uint8),
            thickness=4.0,
            thickness_units="screen",
        )
        if self._com_key != (self.current, key):
            path = path_m[:: max(1, len(path_m) // 400)].astype(np.float32)
            self.server.scene.add_spline_catmull_rom(
                "/com_path",
                points=path,
                color=(30, 90, 220),
                thickness=2.0,
                thickness_units="screen",
            )
            self._com_key = (self.current, key)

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


def _sample(t: FloatArray, at_s: float) -> int:
    """The last sample of the time axis `t` at or before `at_s` (the first before it)."""
    return int(np.clip(np.searchsorted(t, at_s, side="right") - 1, 0, len(t) - 1))


def _spec_sites(spec: Any) -> tuple[str, ...]:
    """The contact spheres' sites of a spec, in the foot model's order (left, then right)."""
    return tuple(getattr(pair, s) for pair in spec.sites.values() for s in ("left", "right"))


def contact_sites(res: Results) -> tuple[str, ...]:
    """The contact spheres' sites of a results folder's robot (the foot model's order)."""
    return _spec_sites(res.spec)


def motions_of(folder: Path) -> Mapping[str, ScenarioMotion]:
    """The viewer's motions of a results folder (no server; for checks and tests)."""
    return _viewed(Path(folder)).motions
