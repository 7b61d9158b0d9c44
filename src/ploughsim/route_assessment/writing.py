"""Write a route assessment's files: route.nc, register.csv, summary.json and the charts.

Each file is written to a temporary sibling and renamed into place, so a reader never
sees half a file; every input is checked before the first file is written.
"""

from __future__ import annotations

import json
from pathlib import Path

from ploughsim.output.atomic import write_text_atomically
from ploughsim.output.writers import json_safe, netcdf_safe_attributes
from ploughsim.route_assessment.chart import alignment_chart, cpt_markers, plan_view
from ploughsim.route_assessment.register import register_csv, register_rows, summary
from ploughsim.studies.sweep import write_dataset

FILES = ("route.nc", "register.csv", "summary.json", "alignment.png", "plan.png")


def write_assessment(dataset, problem, folder: Path) -> dict:
    """Write the assessment's files into ``folder`` (created); returns the summary.

    Everything is read from ``dataset`` (``problem`` is kept for the callers)."""
    folder.mkdir(parents=True, exist_ok=True)
    rows = register_rows(dataset)
    result = summary(dataset, rows)
    stored = dataset.copy()
    stored.attrs = netcdf_safe_attributes(dataset.attrs)
    write_dataset(stored, folder / "route.nc")
    write_text_atomically(folder / "register.csv", register_csv(rows))
    write_text_atomically(
        folder / "summary.json", json.dumps(json_safe(result), indent=2, allow_nan=False) + "\n"
    )
    alignment_chart(
        dataset, folder / "alignment.png", list(zip(*cpt_markers(dataset), strict=True))
    )
    plan_view(dataset, folder / "plan.png")
    return result
