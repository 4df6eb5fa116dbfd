"""The wheel carries the whole package: every code package is listed and every data file is matched.

pyproject.toml lists its packages by hand (the top-level networks/, configs/ and models/ are mapped
into the wheel as data packages, which setuptools' finder cannot see), so a new subpackage or a new
kind of data file would silently be left out of the wheel; these tests catch that. CI also builds
the wheel and runs the main job from it in a fresh venv.
"""

from __future__ import annotations

from pathlib import Path

import pytest

tomllib = pytest.importorskip("tomllib")  # Python >= 3.11; CI runs 3.11

ROOT = Path(__file__).resolve().parent.parent
SETUPTOOLS = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]


def source_folder(package: str) -> Path:
    mapped = SETUPTOOLS["package-dir"].get(package)
    return ROOT / mapped if mapped else ROOT / package.replace(".", "/")


def test_every_code_package_is_listed():
    on_disk = {".".join(p.parent.relative_to(ROOT).parts) for p in (ROOT / "wisemove_sumo").rglob("__init__.py")}
    listed = set(SETUPTOOLS["packages"]) - set(SETUPTOOLS["package-dir"])
    assert listed == on_disk


@pytest.mark.parametrize("package", ["wisemove_sumo.networks", "wisemove_sumo.configs", "wisemove_sumo.models"])
def test_every_data_file_is_matched_by_package_data(package):
    folder = source_folder(package)
    patterns = SETUPTOOLS["package-data"][package]
    files = {p for p in folder.rglob("*") if p.is_file()}
    assert files, f"{folder} is empty"
    matched = {p for pattern in patterns for p in folder.glob(pattern)}  # setuptools' glob: `*` stops at `/`
    unmatched = sorted(p.relative_to(folder).as_posix() for p in files - matched)
    assert not unmatched, f"{package}: not in the wheel: {unmatched}; add a pattern to [tool.setuptools.package-data]"


def test_the_resources_resolve_to_the_mapped_folders():
    from wisemove_sumo import resources

    assert resources.NET_FILE.is_file() and resources.ROUTE_FILE.is_file()
    assert resources.DEFAULT_GRAPH.is_file() and resources.MANUAL_GRAPH.is_file()
    assert (resources.MODELS_DIR / "MANIFEST.json").is_file()
    for name, package in (
        ("networks", "wisemove_sumo.networks"),
        ("configs", "wisemove_sumo.configs"),
        ("models", "wisemove_sumo.models"),
    ):
        assert resources.data_dir(name).resolve() == source_folder(package).resolve()


def test_the_sumo_wheels_and_every_sumo_wheel_they_require_are_pinned_to_one_release():
    from importlib import metadata

    from packaging.requirements import Requirement

    pinned = {
        r.name: str(r.specifier)
        for r in map(Requirement, tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"])
    }
    release = pinned["eclipse-sumo"]
    family, todo = set(), ["eclipse-sumo", "libsumo"]
    while todo:  # what the installed SUMO wheels require, unpinned (e.g. sumo-data>=1.28.0), and so on
        name = todo.pop()
        family.add(name)
        needed = [Requirement(r) for r in metadata.requires(name) or []]
        todo += [r.name for r in needed if r.marker is None and r.name not in family]
    assert {"eclipse-sumo", "libsumo", "sumolib", "traci", "sumo-data"} <= family
    assert {name: pinned.get(name) for name in sorted(family)} == {name: release for name in sorted(family)}
