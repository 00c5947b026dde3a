"""``package://`` paths of makers' URDFs: the folders that hold the named packages.

A URDF names its meshes ``package://<package>/<path>``; the package lives in a folder the user
names (the spec's ``package_roots``) or, for the robots of the ``example-robot-data`` wheel, in
the wheel's share folder, found by itself.
"""

from __future__ import annotations

import importlib.metadata
import re
from collections.abc import Sequence
from pathlib import Path

from jumpgen.errors import RobotSpecError

PACKAGE_URL = re.compile(r"package://+([^/\"']+)/([^\"'\s]*)")
"""``package://<package>/<relative path>`` as it appears in URDF attribute values; extra
slashes after ``package://`` (Talos' ``package:///example-robot-data/...``) are ignored."""
EXAMPLE_ROBOT_DATA = "example-robot-data"


def is_urdf(path: Path) -> bool:
    """Whether a model file is a URDF (by its name: ``.urdf``); any other is an MJCF."""
    return path.suffix.lower() == ".urdf"


def installed_package_roots() -> tuple[Path, ...]:
    """Share folders of installed robot-description wheels (``example-robot-data``), if any."""
    try:
        dist = importlib.metadata.distribution(EXAMPLE_ROBOT_DATA)
    except importlib.metadata.PackageNotFoundError:
        return ()
    share = Path(str(dist.locate_file("cmeel.prefix/share")))
    return (share,) if (share / EXAMPLE_ROBOT_DATA).is_dir() else ()


def resolve_package_url(url: str, roots: Sequence[Path], where: str) -> Path:
    """The file a ``package://`` URL (or a plain path) names, searched in `roots` in order.

    Args:
        url: ``package://pkg/rel/path`` or a filesystem path.
        roots: Folders that hold packages (``<root>/<pkg>/...``).
        where: What names the URL, for the error message (e.g. ``"urdf"``).

    Raises:
        RobotSpecError: No root holds the package, or the file is not in it.
    """
    match = PACKAGE_URL.fullmatch(url)
    if match is None:
        return Path(url)
    package, rel = match.groups()
    holders = [root for root in roots if (root / package).is_dir()]
    if not holders:
        shown = ", ".join(str(r) for r in roots) or "none"
        raise RobotSpecError(
            f"{where} = {url!r}: no package root holds package {package!r} (roots: {shown}); "
            "add its parent folder to package_roots"
        )
    for root in holders:
        if (root / package / rel).is_file():
            return (root / package / rel).resolve()
    raise RobotSpecError(f"{where} = {url!r}: file not found in package {package!r}")
