"""Checks of where a command will write, made before any episode or training runs, so that a run
never ends unable to write its results or overwrites earlier ones unasked."""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path

from wisemove_sumo.errors import OutputPathError


def check_folder(path: Path | None, option: str) -> None:
    """Refuses a folder option (`--out DIR`, `--record DIR`...) that names a file, or that cannot be
    created because a file or a read-only folder stands on its way (None: the option was not given).

    Raises:
        OutputPathError: naming the option, the path and what is in the way.
    """
    if path is None:
        return
    if path.exists() and not path.is_dir():
        raise OutputPathError(f"{option} {path} is a file; give a folder (it is created when missing).")
    existing = next(p for p in (path, *path.parents) if p.exists())
    if not existing.is_dir():
        raise OutputPathError(f"{option} {path} cannot be created: {existing} is a file.")
    if not os.access(existing, os.W_OK | os.X_OK):
        raise OutputPathError(f"{option} {path} cannot be written: {existing} is read-only.")


def check_new_files(paths: Iterable[Path], force: bool, fix: str) -> None:
    """Refuses to overwrite an existing file of `paths` unless `force`; `fix` says how else to avoid it.

    Raises:
        OutputPathError: naming the first existing path (a folder there cannot be overwritten even with --force).
    """
    for path in paths:
        if path.is_dir():
            raise OutputPathError(f"{path} is a folder, where the result file would go; {fix}.")
        if path.exists() and not force:
            raise OutputPathError(f"{path} exists; pass --force to overwrite it, or {fix}.")
