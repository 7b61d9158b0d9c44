"""The one decorator every compiled law uses: numba's ``njit`` with an on-disk cache.

``fastmath`` stays off: the compiled laws must give the same floating-point results as
straightforward IEEE arithmetic, so runs are bitwise repeatable and the laws agree with
their closed forms to rounding.

Cache: numba keys a cached function on its own source file only, not on the functions it
calls from other modules, so after an edit of, say, the terrain law the contact law that
inlines it would load stale machine code. The cache therefore lives in a folder named by
a digest of every module of this package (and of numba's version): any change to any law
starts a fresh cache. The folder is ``$XDG_CACHE_HOME/ploughsim/numba/<digest>``
(``~/.cache`` without XDG_CACHE_HOME); a ``NUMBA_CACHE_DIR`` set by the user wins. Setting
it is numba's process-wide switch, so other numba-cached code in the same process caches
there too.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba


def _cache_folder() -> Path:
    digest = hashlib.sha256(numba.__version__.encode())
    for source in sorted(Path(__file__).parent.glob("*.py")):
        digest.update(source.name.encode())
        digest.update(source.read_bytes())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "ploughsim" / "numba" / digest.hexdigest()[:16]


if not os.environ.get("NUMBA_CACHE_DIR"):
    numba.config.CACHE_DIR = str(_cache_folder())

#: Compile a plain-float function to machine code, cached on disk across runs.
compiled = numba.njit(cache=True, fastmath=False, nogil=True)
#: The same, and inlined into its compiled callers (numba IR inlining). For the small
#: laws taking arrays that the engine calls many times a step: a compiled call owns its
#: array arguments, two atomic reference counts each, and in the engine's load kernel
#: those counts cost as much as the laws' arithmetic. Same arithmetic, same results.
compiled_inline = numba.njit(cache=True, fastmath=False, nogil=True, inline="always")
