"""Check a result folder before a run, so a bad ``--out`` is refused before any work.

A run can take hours; finding only at its end that the folder is a file, read-only or
not creatable wastes them. `prepare_output_folder` creates the folder and writes a probe
file in it, the same operations the run's writing will need.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path


class OutputFolderError(Exception):
    """Results cannot be written to the folder; the message says why, in one line."""


def prepare_output_folder(path: str | os.PathLike[str]) -> Path | None:
    """Create the result folder if needed and check that files can be written in it.

    Parameters
    ----------
    path
        The result folder.

    Returns
    -------
    Path or None
        The outermost folder this call created (the result folder or a parent of it), so
        the caller can remove what it made if the run ends up writing nothing; None if the
        folder was there already.

    Raises
    ------
    OutputFolderError
        If the path is a file (or under one), or the folder cannot be created or written
        to (read-only file system, no permission, full disk).
    """
    folder = Path(path)
    if folder.exists() and not folder.is_dir():
        raise OutputFolderError(f"{folder} exists and is not a folder")
    for parent in folder.absolute().parents:
        if parent.exists():
            if not parent.is_dir():
                raise OutputFolderError(f"{folder} is under {parent}, which is not a folder")
            break
    missing = [folder, *folder.parents]
    missing = [f for f in missing if not f.exists()]
    created = missing[-1] if missing else None
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise OutputFolderError(f"cannot create {folder}: {error.strerror}") from None
    try:
        handle, probe = tempfile.mkstemp(dir=folder, prefix=".partial-probe-")
        os.close(handle)
        os.unlink(probe)
    except OSError as error:
        if created is not None:
            remove_if_empty(folder, created)
        raise OutputFolderError(f"cannot write in {folder}: {error.strerror}") from None
    return created


def remove_if_empty(path: str | os.PathLike[str], up_to: Path | None = None) -> None:
    """Remove a folder that holds nothing (one created for a run that wrote nothing).

    With ``up_to`` (a parent of ``path``, or ``path`` itself), the empty parents up to and
    including it go too: the folders :func:`prepare_output_folder` created.
    """
    folder = Path(path)
    while folder.is_dir() and not any(folder.iterdir()):
        folder.rmdir()
        if up_to is None or folder == Path(up_to):
            break
        folder = folder.parent
