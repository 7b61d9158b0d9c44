"""Memory and output size of a long run: flat-sand towing for hours of simulated time.

Runs ``ploughsim run`` on examples/flat_sand.toml set to HOURS of simulated towing (at
the deck's own 10 ms step and the default record period) as a child process, samples its
resident memory, and stops it with SIGTERM (the run then ends as ``interrupted`` and
writes its results, as a user's Ctrl-C would) when the wall-clock budget is spent. It
prints the peak resident memory (the child's high-water mark, including the final write
of results.nc, summary.json, timeseries.csv and plots), the memory slope over the
stepping, and the output size, each also extrapolated to HOURS when the budget ended
the run early.

    .venv/bin/python benchmarks/long_run.py [HOURS] [BUDGET_MINUTES]

Defaults: 10 h, 15 minutes. The target is a peak under 500 MB whatever the duration.
"""

from __future__ import annotations

import re
import resource
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import xarray as xr

ROOT = Path(__file__).resolve().parents[1]
DECK = ROOT / "examples" / "flat_sand.toml"
#: Resident-memory sampling interval [s].
SAMPLE_PERIOD = 5.0
#: Time left after the SIGTERM for the run to write its results [s].
WRITE_ALLOWANCE = 120.0
MEGABYTE = 1e6


def resident_bytes(pid: int) -> float | None:
    """Resident memory of a process from /proc [bytes], None once it has gone."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return None
    match = re.search(r"^VmRSS:\s+(\d+) kB", status, re.MULTILINE)
    return None if match is None else float(match.group(1)) * 1024.0


def long_deck(folder: Path, hours: float) -> Path:
    """The flat-sand deck with its duration set to ``hours``."""
    text = DECK.read_text(encoding="utf-8")
    duration = f'duration = "{hours * 3600.0:g} s"'
    text, count = re.subn(r"^duration = .*$", duration, text, flags=re.MULTILINE)
    if count != 1:
        raise RuntimeError(f"no single solver duration in {DECK}")
    path = folder / "long_flat_sand.toml"
    path.write_text(text, encoding="utf-8")
    return path


def main(hours: float = 10.0, budget_minutes: float = 15.0) -> None:
    with tempfile.TemporaryDirectory(prefix="ploughsim-long-run-") as scratch:
        folder = Path(scratch)
        deck, out = long_deck(folder, hours), folder / "out"
        command = [sys.executable, "-m", "ploughsim.cli", "run", str(deck), "--out", str(out)]
        started = time.monotonic()
        child = subprocess.Popen([*command, "--quiet"], stdout=subprocess.PIPE, text=True)
        samples, stopped_at = [], None
        while child.poll() is None:
            elapsed = time.monotonic() - started
            rss = resident_bytes(child.pid)
            if rss is not None:
                samples.append((elapsed, rss))
            if stopped_at is None and elapsed > budget_minutes * 60.0:
                child.send_signal(signal.SIGTERM)  # stops cleanly; results are written
                stopped_at = elapsed
            if stopped_at is not None and elapsed > stopped_at + WRITE_ALLOWANCE:
                child.kill()
            time.sleep(SAMPLE_PERIOD)
        wall = time.monotonic() - started
        peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss * 1024.0
        output = child.stdout.read()
        sizes = {path.name: path.stat().st_size for path in out.glob("*") if path.is_file()}
        with xr.open_dataset(out / "results.nc") as data:
            simulated = float(data["time"][-1])
            termination = data.attrs["termination"]
            rows = data.sizes["time"]
    report(hours, simulated, wall, stopped_at, peak, samples, sizes, rows, termination)
    if child.returncode not in (0, 143):
        print(output)
        raise SystemExit(f"the run failed with exit code {child.returncode}")


def report(hours, simulated, wall, stopped_at, peak, samples, sizes, rows, termination):
    """Print the figures, extrapolated to ``hours`` when the run stopped early."""
    target = hours * 3600.0
    scale = target / simulated
    stepping = [(t, rss) for t, rss in samples if stopped_at is None or t < stopped_at]
    # the memory slope over the second half of the stepping (after imports, steady state)
    later = stepping[len(stepping) // 2 :]
    slope = np.polyfit(*zip(*later, strict=True), 1)[0] if len(later) > 2 else 0.0
    speed = simulated / (stopped_at if stopped_at is not None else wall)
    growth_per_hour = slope / speed * 3600.0  # bytes per simulated hour
    print(f"deck: {DECK.name} at {hours:g} h; run ended: {termination}")
    print(f"simulated {simulated / 3600.0:.3f} h ({rows} rows) in {wall / 60.0:.1f} min wall")
    print(f"peak resident memory (stepping and writing): {peak / MEGABYTE:.0f} MB")
    print(f"resident memory at the end of stepping: {stepping[-1][1] / MEGABYTE:.0f} MB")
    print(f"memory slope while stepping: {growth_per_hour / MEGABYTE:+.1f} MB per simulated hour")
    total = sum(sizes.values())
    files = ", ".join(f"{name} {size / MEGABYTE:.1f} MB" for name, size in sorted(sizes.items()))
    print(f"output: {total / MEGABYTE:.1f} MB ({files})")
    if scale > 1.0:
        extrapolated = peak + growth_per_hour * (target - simulated) / 3600.0
        netcdf = sizes.get("results.nc", 0) * scale
        print(
            f"extrapolated to {hours:g} h: peak about {extrapolated / MEGABYTE:.0f} MB, "
            f"output about {total * scale / MEGABYTE:.0f} MB "
            f"(results.nc {netcdf / MEGABYTE:.0f} MB)"
        )


if __name__ == "__main__":
    arguments = [float(value) for value in sys.argv[1:3]]
    main(*arguments)
