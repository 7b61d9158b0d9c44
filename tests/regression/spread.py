"""Measure the floating-point spread of the regression histories across CPU code paths.

The stored histories are compared within a tolerance, and that tolerance must rest on a
measured spread: the same pinned wheels give other last bits on another CPU, because
numpy picks its SIMD kernels (AVX-512, AVX2, SSE) at run time and OpenBLAS its kernels
and thread count. This script reruns every canonical case with those choices forced the
way other machines would make them, and prints, per case, the largest difference from
the default run as a fraction of each channel's scale (the rules of
:func:`regression.histories.differences`), next to what a 1e-5 relative change of the
skid friction coefficient moves (the smallest real change the test must still catch).

Usage (about 5 minutes)::

    .venv/bin/python -m tests.regression.spread
"""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
from tests.regression import histories

#: Environment variants standing for other CPUs and BLAS set-ups.
VARIANTS: dict[str, dict[str, str]] = {
    "default": {},
    "numpy without AVX-512 (an AVX2 CPU)": {
        "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL AVX512_SPR"
    },
    "numpy at its SSE4 baseline": {
        "NPY_DISABLE_CPU_FEATURES": "X86_V3 X86_V4 AVX512_ICL AVX512_SPR"
    },
    "OpenBLAS Haswell kernels, one thread": {
        "OPENBLAS_CORETYPE": "Haswell",
        "OPENBLAS_NUM_THREADS": "1",
    },
    "OpenBLAS Prescott kernels": {"OPENBLAS_CORETYPE": "Prescott"},
}


def _run_in(variant: dict[str, str], case: str, changes: dict | None = None) -> dict:
    code = (
        "import json, sys; from tests.regression import histories as h;"
        "name, extra = sys.argv[1], json.loads(sys.argv[2]);"
        "deck, changes = h.CASES[name]; h.CASES[name] = (deck, {**changes, **extra});"
        "print(json.dumps({k: v.tolist() for k, v in h.run(name).items()}))"
    )
    environment = {**os.environ, **variant}
    output = (
        subprocess.run(
            [sys.executable, "-c", code, case, json.dumps(changes or {})],
            env=environment,
            capture_output=True,
            text=True,
            check=True,
            cwd=histories.ROOT,
        )
        .stdout.strip()
        .splitlines()[-1]
    )
    return {k: np.asarray(v) for k, v in json.loads(output).items()}


def largest_relative_difference(reference: dict, other: dict) -> float:
    """The largest channel difference as a fraction of its scale (the test's rules)."""
    worst = 0.0
    for fraction in np.logspace(-16, -2, 281):
        if not histories.differences(reference, other, fraction):
            return float(fraction)
    return worst if worst else float("inf")


def main() -> None:
    for case in sorted(histories.CASES):
        default = _run_in({}, case)
        spreads = {
            label: largest_relative_difference(default, _run_in(variant, case))
            for label, variant in VARIANTS.items()
            if variant
        }
        friction = histories.CASES[case][0]
        import ploughsim

        mu = ploughsim.load_scenario(histories.ROOT / friction).deck.plough.skids
        changed = _run_in(
            {}, case, {"plough.skids.friction_coefficient": mu.friction_coefficient * (1 + 1e-5)}
        )
        signal = largest_relative_difference(default, changed)
        print(
            f"{case}: spread {max(spreads.values()):.2g} "
            f"({', '.join(f'{k}: {v:.2g}' for k, v in spreads.items())}); "
            f"1e-5 friction change: {signal:.2g}",
            flush=True,
        )


if __name__ == "__main__":
    main()
