"""Where results come from: the command, the commit, the versions; and atomic file writes.

Every result, model and recording this project writes says which command and commit made it,
and is written to a temporary file first and renamed, so nothing half-written is ever read.
"""

from __future__ import annotations

import contextlib
import json
import os
import platform
import shlex
import subprocess
import sys
import tempfile
from collections.abc import Iterator
from datetime import datetime, timezone
from importlib import metadata
from pathlib import Path
from typing import Any

SOURCE_TREE = Path(__file__).resolve().parent.parent
"""The folder above the package: a git checkout for an editable install, site-packages otherwise."""


def _git(*args: str) -> str:
    return subprocess.run(["git", *args], cwd=SOURCE_TREE, capture_output=True, text=True, check=True).stdout.strip()


def git_commit() -> str:
    """The checkout's HEAD commit, with `-dirty` when files differ from it; 'unknown' for an installed
    package (a site-packages folder inside some other repository does not count as our checkout)."""
    try:
        if Path(_git("rev-parse", "--show-toplevel")).resolve() != SOURCE_TREE:
            return "unknown"
        dirty = _git("status", "--porcelain", "--untracked-files=no")
        return _git("rev-parse", "HEAD") + ("-dirty" if dirty else "")
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def command_line() -> str:
    """The command that is running, as a user would type it (`python -m wisemove_sumo ...` names the
    module, not the path of its __main__.py; the console script is `wisemove-sumo ...`)."""
    program = Path(sys.argv[0])
    if program.name == "__main__.py" and program.parent.name == "wisemove_sumo":
        head = ["python", "-m", "wisemove_sumo"]
    elif program.name == "wisemove-sumo":
        head = ["wisemove-sumo"]
    else:
        head = ["python", sys.argv[0]]
    return " ".join(shlex.quote(a) for a in [*head, *sys.argv[1:]])


def made_by(provenance: dict[str, Any]) -> str:
    """How a report names what made it: "`command` at commit `abc...`" in a checkout; for an installed
    package, which has no commit, "`command` with wisemove_sumo 0.1.0 (installed package)"."""
    command = f"`{provenance['command']}`"
    if provenance["commit"] != "unknown":
        return f"{command} at commit `{provenance['commit']}`"
    version = provenance.get("versions", {}).get("wisemove_sumo", "unknown")
    return f"{command} with wisemove_sumo {version} (installed package)"


def versions() -> dict[str, str]:
    """Versions of Python and the packages a result depends on."""
    found = {"python": platform.python_version()}
    for package in ("wisemove_sumo", "eclipse-sumo", "libsumo", "stable-baselines3", "torch", "gymnasium", "numpy"):
        try:
            found[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            found[package] = "not installed"
    return found


def stamp() -> dict[str, Any]:
    """The provenance block every result file carries."""
    return {
        "command": command_line(),
        "commit": git_commit(),
        "created": datetime.now(timezone.utc).isoformat(),
        "versions": versions(),
    }


@contextlib.contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """A temporary path beside `path` to write to; renamed onto `path` when the block succeeds, deleted
    when it fails, so a reader sees the old file or the whole new one, never half of it.

    The temporary name keeps `path`'s suffix (writers such as SB3's `save` and Pillow go by it).

    >>> with atomic_path(Path(tempfile.mkdtemp()) / "a.txt") as tmp:
    ...     _ = tmp.write_text("whole")
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, name = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=f".tmp{path.suffix}")
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_atomic(path: str | Path, text: str) -> Path:
    """Writes `text` to `path` through a temporary file in the same folder and a rename."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)
    return Path(path)


def write_json(path: str | Path, data: Any) -> Path:
    """Atomically writes `data` as indented JSON."""
    return write_atomic(path, json.dumps(data, indent=2, sort_keys=False, default=str) + "\n")
