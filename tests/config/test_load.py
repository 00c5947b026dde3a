"""`load_config`: every unusable file is one `ConfigError` line naming it, never a traceback.

Permission cases need a user that permissions apply to: as root the test drops to the
effective user id of `nobody` for the call (and restores root after), as any other user the
file modes apply as they are; where neither works the case is skipped with the reason.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from jumpgen.config import default_config, load_config
from jumpgen.errors import ConfigError
from unprivileged import unprivileged


def _load_error(path: Path | str) -> ConfigError:
    with pytest.raises(ConfigError) as err:
        load_config(path)
    message = str(err.value)
    assert err.value.key == "--config"
    assert str(path) in message
    assert "\n" not in message
    return err.value


def test_none_gives_the_defaults() -> None:
    assert load_config(None) == default_config()


def test_a_valid_file_loads(tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text("[slip]\nstiffness_n_per_m = 6000\n", encoding="utf-8")
    assert load_config(p).slip.stiffness_n_per_m == 6000.0


def test_missing_file(tmp_path: Path) -> None:
    assert "nope.toml': file not found" in str(_load_error(tmp_path / "nope.toml"))


def test_a_folder(tmp_path: Path) -> None:
    assert "is a folder, not a TOML file" in str(_load_error(tmp_path))


def test_a_device() -> None:
    assert "is a character device, not a TOML file" in str(_load_error(Path("/dev/zero")))


def test_not_utf8(tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_bytes(bytes(range(128, 256)))
    assert "UTF-8" in str(_load_error(p))


def test_not_toml(tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text("[slip\nstiffness_n_per_m = 1\n", encoding="utf-8")
    assert "valid TOML" in str(_load_error(p))


def test_unreadable_file(shared_dir: Path) -> None:
    p = shared_dir / "c.toml"
    p.write_text("[slip]\n", encoding="utf-8")
    p.chmod(0o000)
    with unprivileged():
        err = _load_error(p)
    assert "a readable TOML file" in str(err)


def test_file_in_an_unreadable_folder(shared_dir: Path) -> None:
    """`Path.is_file` itself raises PermissionError here (not only the read)."""
    locked = shared_dir / "locked"
    locked.mkdir()
    (locked / "c.toml").write_text("[slip]\n", encoding="utf-8")
    locked.chmod(0o000)
    with unprivileged():
        err = _load_error(locked / "c.toml")
    assert "a readable TOML file (Permission denied)" in str(err)


def test_bad_value_in_a_file_names_the_key(tmp_path: Path) -> None:
    p = tmp_path / "c.toml"
    p.write_text("[sim]\ntimestep_s = 1e-9\n", encoding="utf-8")
    with pytest.raises(ConfigError) as err:
        load_config(p)
    assert err.value.key == "sim.timestep_s"
    assert str(err.value) == "config: sim.timestep_s = 1e-09: a number >= 1e-05 and <= 0.005 [s]"
