"""The studies' shared skeleton: the canonical JSON round trip, one metric naming scheme,
and imports that run one way (no private names across modules, no cycles, the report
apart from the studies)."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

import ploughsim
from ploughsim.deck.loader import Scenario
from ploughsim.studies import metrics

SOURCE = Path(__file__).parent.parent / "src" / "ploughsim"
EXAMPLE = Path(__file__).parent.parent / "examples" / "flat_sand.toml"


def _imports(path: Path) -> list[tuple[str, list[str]]]:
    """``(module, names)`` of every ``from ploughsim... import`` in the file."""
    found = []
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and (node.module or "").startswith("ploughsim"):
            found.append((node.module, [alias.name for alias in node.names]))
        elif isinstance(node, ast.Import):
            found += [(a.name, []) for a in node.names if a.name.startswith("ploughsim")]
    return found


def test_a_scenario_is_rebuilt_from_its_canonical_json():
    scenario = ploughsim.load_scenario(EXAMPLE)
    again = Scenario.from_canonical_json(scenario.canonical_json, str(scenario.source))
    assert again.canonical_json == scenario.canonical_json
    assert again.source == scenario.source
    assert Scenario.from_canonical_json(scenario.canonical_json, "").source is None


def test_metrics_take_units_and_names_from_the_shared_tables():
    attributes = metrics.metric_attributes({"share_depth": ("minimum", "maximum")})
    assert attributes["share_depth_minimum"]["units"] == "m"
    assert "smallest" in attributes["share_depth_minimum"]["long_name"]
    with pytest.raises(KeyError):
        metrics.metric_name("share_depth", "min")


@pytest.mark.parametrize("study", ["sandwaves", "steering", "slopes", "towline"])
def test_study_metrics_of_a_shared_quantity_use_the_shared_names(study):
    module = __import__(f"ploughsim.studies.{study}", fromlist=["OUTPUT_ATTRIBUTES"])
    for name, attrs in module.OUTPUT_ATTRIBUTES.items():
        quantity, _, statistic = name.rpartition("_")
        if quantity in metrics.QUANTITIES:
            assert statistic in metrics.STATISTICS, name
            assert attrs["units"] == metrics.QUANTITIES[quantity][0], name


def test_no_study_or_report_module_imports_another_modules_private_names():
    for path in [*(SOURCE / "studies").glob("*.py"), *(SOURCE / "report").glob("*.py")]:
        for module, names in _imports(path):
            private = [n for n in names if n.startswith("_") and not n.startswith("__")]
            assert not private, f"{path.relative_to(SOURCE)} imports {private} from {module}"


def test_the_report_does_not_import_the_studies():
    for path in (SOURCE / "report").rglob("*.py"):
        for module, _ in _imports(path):
            assert not module.startswith("ploughsim.studies"), path.name


def test_the_study_modules_import_no_cycle():
    folder = SOURCE / "studies"
    graph = {
        path.stem: {
            module.rsplit(".", 1)[-1]
            for module, _ in _imports(path)
            if module.startswith("ploughsim.studies.")
        }
        for path in folder.glob("*.py")
        if path.stem != "__init__"
    }

    def reaches(start: str, target: str, seen: set[str]) -> bool:
        for following in graph.get(start, ()):
            if following == target or (
                following not in seen and reaches(following, target, seen | {following})
            ):
                return True
        return False

    cyclic = sorted(name for name in graph if reaches(name, name, {name}))
    assert not cyclic, f"import cycles through {cyclic}"
