"""The recording package's public API and its layering: it builds on the world and base modules only."""

from __future__ import annotations

import ast
from pathlib import Path

import wisemove_sumo.errors
import wisemove_sumo.recording as recording

PACKAGE = Path(recording.__file__).resolve().parent
ALLOWED = (
    "wisemove_sumo.errors",
    "wisemove_sumo.provenance",
    "wisemove_sumo.json_config",
    "wisemove_sumo.resources",
    "wisemove_sumo.world",
    "wisemove_sumo.verifier",
    "wisemove_sumo.recording",
)
"""What recording may import: never options, backends, hierarchy, planner, evaluation or training."""


def _imports(path: Path) -> list[str]:
    names = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            names += [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.append(node.module)
    return names


def _isort_key(name: str) -> tuple[int, str]:
    """Constants, then classes, then functions, each alphabetical (ruff's RUF022 order)."""
    return (0 if name.isupper() else 1 if name[0].isupper() else 2), name


def test_all_is_sorted_and_every_name_is_importable():
    assert recording.__all__ == sorted(recording.__all__, key=_isort_key)
    for name in recording.__all__:
        assert getattr(recording, name) is not None


def test_errors_live_in_the_errors_module():
    assert recording.RecordingError is wisemove_sumo.errors.RecordingError
    assert recording.ReplayError is wisemove_sumo.errors.ReplayError
    assert issubclass(recording.RecordingError, ValueError) and issubclass(recording.ReplayError, RuntimeError)


def test_recording_imports_only_the_world_and_base_modules():
    for path in sorted(PACKAGE.glob("*.py")):
        own = [name for name in _imports(path) if name.startswith("wisemove_sumo")]
        bad = [name for name in own if not any(name == a or name.startswith(a + ".") for a in ALLOWED)]
        assert bad == [], path.name


def test_the_writer_reads_the_world_not_libsumo():
    assert not [name for name in _imports(PACKAGE / "writer.py") if name.startswith(("libsumo", "traci"))]
