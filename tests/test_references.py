"""References: every run names the publications of the laws it used, and every citation of
docs/references.md in the repository points at a section that exists."""

from __future__ import annotations

import re
import typing
from pathlib import Path

from ploughsim.deck.schema import Soil, Towline
from ploughsim.references import (
    CATHIE_WINTGENS_2001,
    HALL_GOUPEE_2015,
    REECE_1964,
    SOIL_MODEL_REFERENCES,
    TOWLINE_REFERENCES,
    references_for,
    references_text,
)

ROOT = Path(__file__).parent.parent
CITED = re.compile(r"references\.md#([a-z0-9-]+)")


def _anchor(heading: str) -> str:
    """GitHub's anchor of a Markdown heading (lower case, spaces to hyphens)."""
    text = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return text.replace(" ", "-")


def test_every_soil_law_and_towline_kind_has_its_references():
    soil_models = {
        section.model_fields["model"].default
        for section in typing.get_args(typing.get_args(Soil)[0])
    }
    assert soil_models == set(SOIL_MODEL_REFERENCES)
    kinds = set(typing.get_args(Towline.model_fields["kind"].annotation))
    assert kinds == set(TOWLINE_REFERENCES)


def test_a_run_names_only_the_laws_it_used():
    wedge = references_for("wedge_mechanics", "dynamic")
    assert REECE_1964 in wedge and HALL_GOUPEE_2015 in wedge
    assert CATHIE_WINTGENS_2001 not in wedge
    assert REECE_1964 not in references_for("sand_cathie_wintgens", "rigid")
    # split back as the report does: each citation whole, none repeated
    parts = references_text("sand_cathie_wintgens", "catenary").split("; ")
    assert parts == list(references_for("sand_cathie_wintgens", "catenary"))
    assert len(parts) == len(set(parts))


def test_citations_of_the_references_page_point_at_its_sections():
    page = (ROOT / "docs" / "references.md").read_text()
    anchors = {_anchor(line[3:]) for line in page.splitlines() if line.startswith("## ")}
    files = [ROOT / "README.md"]
    for folder in ("src", "docs", "examples", "tests", "benchmarks"):
        files += [p for p in (ROOT / folder).rglob("*") if p.suffix in (".py", ".md", ".toml")]
    for path in files:
        if "egg-info" in path.parts[-2]:
            continue  # generated
        text = path.read_text()
        assert "shared/" + "reference" not in text, path  # files outside the repository
        for anchor in CITED.findall(text):
            assert anchor in anchors, f"{path.relative_to(ROOT)} cites #{anchor}"
