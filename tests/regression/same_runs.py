"""Same machine, same numbers: every variable of the canonical runs, before and after a change.

For a refactor that must not change a single result (issue 12 asked for 1e-12), the
portable regression tolerance of :mod:`tests.regression.histories` (1e-6 to 1e-5, set by
the spread between CPUs and BLAS builds) is far too loose. This tool stores *every*
variable of each canonical run on this machine, then compares a later run against it::

    python -m tests.regression.same_runs save /tmp/before     # on the commit before
    python -m tests.regression.same_runs compare /tmp/before  # on the commit after

It prints, per run, the largest difference of any variable relative to that variable's
largest magnitude (exactly 0 means bit-identical) and exits 1 above ``--relative``
(default 1e-12). It is a regression tool, not a physics test, and is not in the suite.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import xarray as xr
from tests.regression.histories import CASES, ROOT


def run_dataset(name: str) -> xr.Dataset:
    import ploughsim

    deck, changes = CASES[name]
    scenario = ploughsim.load_scenario(ROOT / deck).with_changes(changes)
    return ploughsim.simulate(scenario).data.load()


def worst_difference(before: xr.Dataset, after: xr.Dataset) -> tuple[float, str]:
    worst, where = 0.0, ""
    for name in sorted(set(before.data_vars) | set(after.data_vars)):
        if name not in before or name not in after:
            return float("inf"), f"{name}: only in one run"
        a, b = before[name].values, after[name].values
        if a.shape != b.shape:
            return float("inf"), f"{name}: shape {a.shape} against {b.shape}"
        if not np.issubdtype(a.dtype, np.number):
            if not np.array_equal(a, b):
                return float("inf"), f"{name}: differs"
            continue
        scale = max(float(np.nanmax(np.abs(a))) if a.size else 0.0, 1e-300)
        same_nan = np.array_equal(np.isnan(a), np.isnan(b))
        difference = float(np.nanmax(np.abs(a - b))) / scale if a.size else 0.0
        if not same_nan:
            difference = float("inf")
        if difference > worst:
            worst, where = difference, name
    return worst, where


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("action", choices=("save", "compare"))
    parser.add_argument("folder", type=Path)
    parser.add_argument("--relative", type=float, default=1e-12)
    parser.add_argument("--case", action="append", choices=sorted(CASES))
    arguments = parser.parse_args(argv)
    arguments.folder.mkdir(parents=True, exist_ok=True)
    failed = False
    for name in arguments.case or sorted(CASES):
        data = run_dataset(name)
        path = arguments.folder / f"{name}.nc"
        if arguments.action == "save":
            data.to_netcdf(path)
            print(f"{name}: saved {path}")
            continue
        with xr.open_dataset(path) as before:
            worst, where = worst_difference(before.load(), data)
        failed |= worst > arguments.relative
        print(f"{name}: largest relative difference {worst:.3g} ({where or 'none'})")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
