"""The one decorator every compiled law uses: numba's ``njit`` with an on-disk cache.

``fastmath`` stays off: the compiled laws must give the same floating-point results as
straightforward IEEE arithmetic, so runs are bitwise repeatable and the laws agree with
their closed forms to rounding.
"""

from __future__ import annotations

import numba

#: Compile a plain-float function to machine code, cached on disk across runs.
compiled = numba.njit(cache=True, fastmath=False, nogil=True)
