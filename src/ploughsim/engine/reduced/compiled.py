"""The decorator of the compiled engine: numba ``njit`` cached in a folder of its own.

numba keys a cached function on its own source file only, not on the functions it calls
from other modules (see :mod:`ploughsim.laws.compiled`). The engine's functions call one
another across this package and call the laws, so their cache folder is named by a digest
of every module of both packages (and numba's version): any edit of either starts a fresh
cache. The folder is set only while each function is decorated (numba reads it then), so
the laws keep theirs.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import numba

import ploughsim.laws.compiled as laws_compiled


def _cache_folder() -> str:
    digest = hashlib.sha256(numba.__version__.encode())
    here = Path(__file__).parent
    for source in sorted([*here.glob("*.py"), *Path(laws_compiled.__file__).parent.glob("*.py")]):
        digest.update(source.name.encode())
        digest.update(source.read_bytes())
    return str(Path(numba.config.CACHE_DIR).parent / f"engine-{digest.hexdigest()[:16]}")


_FOLDER = _cache_folder()


def compiled(function, inline: str = "never"):
    """``numba.njit(cache=True, fastmath=False, nogil=True)`` with the engine's cache folder."""
    previous = numba.config.CACHE_DIR
    numba.config.CACHE_DIR = _FOLDER
    try:
        return numba.njit(cache=True, fastmath=False, nogil=True, inline=inline)(function)
    finally:
        numba.config.CACHE_DIR = previous


def compiled_inline(function):
    """:func:`compiled`, and inlined into its compiled callers (numba IR inlining).

    For the step's inner functions that take many arrays (the system and input tuples,
    the workspaces): a compiled call owns its array arguments, two atomic reference
    counts each, which cost as much as the residual's arithmetic. Same arithmetic, same
    results; the whole Newton step compiles into a few functions.
    """
    return compiled(function, inline="always")
