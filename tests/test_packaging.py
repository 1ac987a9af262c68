"""The package as installed, not as checked out: every package of the source tree and the
bundled scenes and schemas are in the wheel (``movplan bench`` plans the scenes from it)."""

from __future__ import annotations

import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

from .conftest import ROOT


def _source_packages() -> set[str]:
    found = set()
    for top in ("movplan", "recorder", "replay"):
        for init in (ROOT / top).rglob("__init__.py"):
            found.add(".".join(init.parent.relative_to(ROOT).parts))
    return found


def test_the_package_list_names_every_package_of_the_tree() -> None:
    listed = set(
        tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]["packages"]
    )
    assert _source_packages() <= listed


def test_the_wheel_ships_the_scenes_and_schemas(tmp_path: Path) -> None:
    r = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "-q", "--no-deps", "-w", str(tmp_path), str(ROOT)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert r.returncode == 0, r.stderr
    (wheel,) = tmp_path.glob("movplan-*.whl")
    names = set(zipfile.ZipFile(wheel).namelist())
    for folder in ("paper", "examples", "bench"):
        for scene in (ROOT / "scenes" / folder).rglob("*.json"):
            assert f"movplan/scenes/{scene.relative_to(ROOT / 'scenes').as_posix()}" in names
    for svg in (ROOT / "scenes" / "sources").rglob("*.svg"):
        assert f"movplan/scenes/{svg.relative_to(ROOT / 'scenes').as_posix()}" in names
    for schema in (ROOT / "movplan" / "schemas").rglob("*.json"):
        assert f"movplan/{schema.relative_to(ROOT / 'movplan').as_posix()}" in names
    assert not any(n.startswith("tests/") for n in names)
