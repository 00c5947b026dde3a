"""Speed of the report's frames (`jumpgen.report.frames`): supersampled against MuJoCo's MSAA.

Renders the animation frames of one scenario of a results folder (the report's own rows,
camera and force arrows: `scenario_frames`, `gif_rows`) twice, alternately, in one process:

- ``msaa``: a plain ``mujoco.Renderer`` of the frame's size on the model as its MJCF gives it
  (MuJoCo's default 4x MSAA, the 1280x720 offscreen buffer): how the report drew its frames
  before;
- ``supersampled``: the report's renderer (`open_renderer`, `render_pose`): drawn at
  `SUPERSAMPLING` times the size without MSAA and box-averaged down.

Prints one JSON object: the process (CPU) and wall time per frame of each [ms] (medians of
the repeats), ``cpu_ratio`` / ``wall_ratio`` (supersampled over MSAA), and how the images
differ: ``pixels_differ`` (share of pixels with any channel different), ``pixels_over_16``
(by more than 16 of 255) and ``max_difference`` (of 255).

Usage: python benchmarks/bench_frames.py RESULTS_FOLDER [--scenario KEY] [--repeats N] --json
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import time
from pathlib import Path

import mujoco
import numpy as np

from jumpgen.report.animation import ScenarioFrames, gif_rows, scenario_frames
from jumpgen.report.frames import (
    add_force_arrows,
    contact_forces,
    open_renderer,
    render_pose,
)
from jumpgen.report.load import load_results
from jumpgen.report.write import FRAME_HEIGHT_PX, FRAME_WIDTH_PX, _model


def msaa_frame(renderer: mujoco.Renderer, data: mujoco.MjData, sf: ScenarioFrames, row: int):  # type: ignore[no-untyped-def]
    """One frame as the report drew it with MSAA: the same scene, read at the frame's size."""
    model = renderer.model
    data.qpos[:] = sf.qpos[row]
    data.qvel[:] = 0.0
    mujoco.mj_forward(model, data)
    renderer.update_scene(data, camera=sf.view.mjv_camera())
    renderer.scene.flags[mujoco.mjtRndFlag.mjRND_SHADOW] = 0
    forces = contact_forces(sf.s.sim, row, sf.sites)
    add_force_arrows(renderer.scene, model, data, forces, sf.radius_m)
    return np.asarray(renderer.render(), dtype=np.uint8)


def timed(frame, rows) -> tuple[float, float, list[np.ndarray]]:  # type: ignore[no-untyped-def]
    """CPU and wall time per frame [s] of rendering `rows`, and the images."""
    c0, t0 = time.process_time(), time.perf_counter()
    images = [frame(r) for r in rows]
    n = len(rows)
    return (time.process_time() - c0) / n, (time.perf_counter() - t0) / n, images


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("results", type=Path, help="a results folder (jumpgen run / one method)")
    ap.add_argument("--scenario", default=None, help="scenario key (default: the first)")
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--json", action="store_true", help="print JSON (the only output)")
    args = ap.parse_args()
    res = load_results(args.results)
    model = _model(res)
    key = args.scenario or next(iter(res.scenarios))
    sf = scenario_frames(res, model, key)
    rows = list(gif_rows(sf))
    times: dict[str, list[tuple[float, float]]] = {"msaa": [], "supersampled": []}
    old: list[np.ndarray] = []
    new: list[np.ndarray] = []
    plain = mujoco.Renderer(model, FRAME_HEIGHT_PX, FRAME_WIDTH_PX)
    data = mujoco.MjData(model)
    try:
        with open_renderer(model, FRAME_WIDTH_PX, FRAME_HEIGHT_PX) as renderer:
            drawn = mujoco.MjData(renderer.model)
            for _ in range(args.repeats):
                cpu, wall, old = timed(lambda r: msaa_frame(plain, data, sf, r), rows)
                times["msaa"].append((cpu, wall))
                cpu, wall, new = timed(
                    lambda r: render_pose(
                        renderer,
                        drawn,
                        sf.qpos[r],
                        sf.view,
                        contact_forces(sf.s.sim, r, sf.sites),
                        sf.radius_m,
                    ),
                    rows,
                )
                times["supersampled"].append((cpu, wall))
    finally:
        plain.close()
    diff = np.stack(
        [np.abs(a.astype(int) - b.astype(int)).max(axis=2) for a, b in zip(old, new, strict=True)]
    )
    med = {k: [statistics.median(x[i] for x in v) for i in (0, 1)] for k, v in times.items()}
    out = {
        "results": str(args.results),
        "scenario": key,
        "frames": len(rows),
        "frame_px": [FRAME_WIDTH_PX, FRAME_HEIGHT_PX],
        "mesh_faces": int(model.nmeshface),
        "msaa_samples": int(model.vis.quality.offsamples),
        "msaa_cpu_ms": 1e3 * med["msaa"][0],
        "msaa_wall_ms": 1e3 * med["msaa"][1],
        "supersampled_cpu_ms": 1e3 * med["supersampled"][0],
        "supersampled_wall_ms": 1e3 * med["supersampled"][1],
        "cpu_ratio": med["supersampled"][0] / med["msaa"][0],
        "wall_ratio": med["supersampled"][1] / med["msaa"][1],
        "pixels_differ": float((diff > 0).mean()),
        "pixels_over_16": float((diff > 16).mean()),
        "max_difference": int(diff.max()),
        "load_average": os.getloadavg()[0],
    }
    print(json.dumps(out, indent=2) if args.json else out)


if __name__ == "__main__":
    main()
