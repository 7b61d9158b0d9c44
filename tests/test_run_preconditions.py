"""Bad input ends in a one-line refusal (exit 2, nothing written), and ``check`` agrees
with ``run`` (issue 11, defects 5, 8, 9, 11 and 13).

Each deck is an example with a few keys changed, written to a temporary folder with the
files it names, and given to the command line in this process.
"""

from __future__ import annotations

import shutil
import tomllib
from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.calibration import calibrate, read_tow_log
from ploughsim.cli import main
from ploughsim.deck.loader import DeckError
from ploughsim.deck.toml_writer import dumps

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
DELETE = object()  # a change that removes the key


def write_deck(folder: Path, example: str, changes: dict) -> Path:
    """The example deck with dotted keys changed (``DELETE`` removes one), in ``folder``."""
    raw = tomllib.loads((EXAMPLES / example).read_text(encoding="utf-8"))
    raw.pop("output", None)
    for dotted, value in changes.items():
        target = raw
        *parents, leaf = dotted.split(".")
        for key in parents:
            target = target.setdefault(key, {})
        if value is DELETE:
            target.pop(leaf, None)
        else:
            target[leaf] = value
    path = folder / "deck.toml"
    path.write_text(dumps(raw), encoding="utf-8")
    return path


def refused(capsys, arguments: list[str], *expected: str) -> str:
    """Run the command, require exit 2 with a message holding ``expected``; return it."""
    assert main(arguments) == 2
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err + captured.out
    for text in expected:
        assert text in captured.err
    return captured.err


def write_soundings(path: Path, points) -> Path:
    lines = ["x,y,z"] + [f"{x:g},{y:g},{z:g}" for x, y, z in points]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    return path


def bathymetry(file: str, **keys) -> dict:
    return {"seabed.bathymetry": {"file": file, **keys}, "seabed.kind": DELETE}


# --- defects 5 and 13: absurd values refused by the deck, for check and run alike --------
@pytest.mark.parametrize(
    ("changes", "key"),
    [
        ({"towline.damping": 1e300}, "towline.damping"),
        ({"towline.length": "1e30 m"}, "towline.length"),
        ({"solver.duration": "0.001 s"}, "solver.duration: must be at least one time step"),
        ({"solver.duration": "1e12 s"}, "solver.duration: at most 1e+08 time steps"),
        ({"seabed.water_depth": "1e300 m"}, "seabed.water_depth"),
        ({"plough.heel": {"contact_damping": 1e300}}, "plough.heel.contact_damping"),
        ({"plough.body": {"mass": 1e-9}}, "plough.body.mass"),
        ({"plough.body": {"inertia": [1e-9, 1e-9, 1e-9]}}, "plough.body.inertia"),
    ],
    ids=["damping", "line-length", "short", "long", "water", "heel-damping", "mass", "inertia"],
)
@pytest.mark.parametrize("command", ["check", "run"])
def test_absurd_values_are_refused_naming_the_key(tmp_path, capsys, changes, key, command):
    deck = write_deck(tmp_path, "flat_sand.toml", changes)
    out = tmp_path / "results"
    arguments = [command, str(deck)] + (["--out", str(out), "--quiet"] if command == "run" else [])
    refused(capsys, arguments, key)
    assert not out.exists()


def test_a_dynamic_line_below_the_bridle_is_refused(tmp_path, capsys):
    deck = write_deck(
        tmp_path,
        "sea_state_tow.toml",
        {"vessel.tow_point_height": 0.0, "vessel.motion_file": DELETE},
    )
    out = tmp_path / "results"
    refused(capsys, ["run", str(deck), "--out", str(out), "--quiet"], "vessel.tow_point_height")
    refused(capsys, ["check", str(deck)], "vessel.tow_point_height")
    assert not out.exists()


def test_a_cpt_reading_of_1e10_mpa_is_refused(tmp_path, capsys):
    (tmp_path / "cpt").mkdir()
    rows = (EXAMPLES / "cpt" / "synthetic_cpt.csv").read_text().splitlines()
    rows[3] = "0.15,1e10,59.1,1.5"
    (tmp_path / "cpt" / "synthetic_cpt.csv").write_text("\n".join(rows) + "\n")
    deck = write_deck(tmp_path, "cpt_profile.toml", {})
    refused(capsys, ["check", str(deck)], "soil.profile", "qc", "at most 200 MPa")


SURVEY = [(x, y, 0.0) for x in (-100.0, 0.0, 200.0, 500.0) for y in (-45.0, 0.0, 45.0)]


@pytest.mark.parametrize(
    ("points", "keys", "expected"),
    [
        ([(x, y, 1e30 if x == 0.0 else 0.0) for x, y, _ in SURVEY], {}, "+/- 12000 m"),
        ([(0, 0, 0), (1, 1, 0), (2, 2, 0)], {}, "the points lie on a line"),
        ([(0, 0, 0), (600, 0, 0), (0, 90, 0), (600, 90, 1)], {"spacing": "1 mm"}, "nodes"),
    ],
    ids=["elevation-1e30", "collinear", "one-millimetre-grid"],
)
def test_bad_bathymetry_is_refused(tmp_path, capsys, points, keys, expected):
    write_soundings(tmp_path / "bed.csv", points)
    deck = write_deck(tmp_path, "flat_sand.toml", bathymetry("bed.csv", **keys))
    refused(capsys, ["check", str(deck)], "seabed.bathymetry.file", expected)


def test_a_folder_as_motion_file_or_tow_log_is_refused(tmp_path, capsys):
    (tmp_path / "motion.csv").mkdir()
    deck = write_deck(tmp_path, "flat_sand.toml", {"vessel.motion_file": "motion.csv"})
    refused(capsys, ["check", str(deck)], "vessel.motion_file", "is a folder")
    (tmp_path / "log.csv").mkdir()
    out = tmp_path / "fit"
    calibration = ["calibrate", str(deck), str(tmp_path / "log.csv"), "--out", str(out)]
    refused(capsys, calibration, "is a folder")
    assert not out.exists()


# --- defect 8: check runs what run runs before its first step, and warns on coverage -----
def test_check_reads_the_motion_file(tmp_path, capsys):
    (tmp_path / "motion.csv").write_text("time [s],heave [m]\n0,0\n1,0.1\n", encoding="utf-8")
    deck = write_deck(tmp_path, "flat_sand.toml", {"vessel.motion_file": "motion.csv"})
    refused(capsys, ["check", str(deck)], "vessel.motion_file", "at least 4 samples")


def test_check_refuses_a_deck_without_a_steady_state(tmp_path, capsys):
    deck = write_deck(
        tmp_path,
        "onshore_field_trial.toml",
        # inside the linkage's reach (0.400 m), but the shoes cannot reach the bed
        {"control.target_depth": "0.40 m"},
    )
    refused(capsys, ["check", str(deck)], "no steady towing state")


def warnings_of(capsys, deck: Path) -> str:
    assert main(["check", str(deck)]) == 0
    captured = capsys.readouterr()
    assert "Traceback" not in captured.err
    return captured.out


def test_check_warns_of_a_cpt_shallower_than_the_trench(tmp_path, capsys):
    (tmp_path / "cpt").mkdir()
    rows = (EXAMPLES / "cpt" / "synthetic_cpt.csv").read_text().splitlines()
    (tmp_path / "cpt" / "synthetic_cpt.csv").write_text("\n".join(rows[:2]) + "\n")
    out = warnings_of(capsys, write_deck(tmp_path, "cpt_profile.toml", {}))
    assert "warning: soil.profile.cpt.file: the CPT reaches 0.05 m" in out


def test_check_warns_of_a_plough_outside_the_bathymetry(tmp_path, capsys):
    write_soundings(tmp_path / "bed.csv", [(x, y, 0.0) for x in (0, 2) for y in (0, 2)])
    out = warnings_of(capsys, write_deck(tmp_path, "flat_sand.toml", bathymetry("bed.csv")))
    assert "warning: seabed.bathymetry.file: the grid covers x 0 to 2 m" in out


def test_check_warns_of_soundings_repeated_with_other_heights(tmp_path, capsys):
    points = [*SURVEY, (200.0, 0.0, 0.5)]
    write_soundings(tmp_path / "bed.csv", points)
    out = warnings_of(capsys, write_deck(tmp_path, "flat_sand.toml", bathymetry("bed.csv")))
    assert "1 position(s) sounded more than once with different heights" in out


# --- defect 9: a nonsense log is refused, a non-finite fit is not "converged" -------------
def test_a_tow_log_of_1e300_kn_is_refused(tmp_path, capsys):
    log = tmp_path / "log.csv"
    log.write_text(
        "depth [m],speed [m/h],tow_force [kN]\n"
        + "".join(f"{0.5 + 0.1 * i},{100 + 50 * i},1e300\n" for i in range(8)),
        encoding="utf-8",
    )
    deck = write_deck(tmp_path, "onshore_field_trial.toml", {})
    out = tmp_path / "fit"
    refused(
        capsys,
        ["calibrate", str(deck), str(log), "--out", str(out)],
        "tow_force",
        "at most 5e+07 N",
    )
    assert not out.exists()


def test_a_fit_with_non_finite_residuals_is_reported_failed():
    scenario = ploughsim.load_scenario(EXAMPLES / "onshore_field_trial.toml")
    log = read_tow_log(EXAMPLES / "logs" / "synthetic_sand_tow_log.csv")
    # a log past the reader's checks, as one built in code could be: forces of 1e300 kN
    object.__setattr__(log, "tow_force", np.full_like(log.tow_force, 1e303))
    with np.errstate(all="ignore"):
        result = calibrate(scenario, log)
    assert not result.converged
    assert "the fit failed" in result.warnings[-1]


# --- defect 11: paths a deck controls -----------------------------------------------------
@pytest.mark.parametrize("directory", ["../elsewhere", "/tmp/ploughsim-anywhere", "a/../../b"])
def test_an_output_directory_outside_the_deck_folder_is_refused(tmp_path, capsys, directory):
    deck = write_deck(tmp_path, "flat_sand.toml", {"output.directory": directory})
    refused(capsys, ["check", str(deck)], "output.directory")
    with pytest.raises(DeckError, match="output.directory"):
        ploughsim.load_scenario(EXAMPLES / "flat_sand.toml").with_changes(
            {"output.directory": directory}
        )


SECRET = "SECRET-PASSWORD-HASH-0123456789-abcdefghijklmnop"


@pytest.mark.parametrize(
    ("example", "link", "changes", "key"),
    [
        ("flat_sand.toml", "motion.csv", {"vessel.motion_file": "motion.csv"}, "vessel"),
        ("flat_sand.toml", "bed.csv", bathymetry("bed.csv"), "seabed.bathymetry.file"),
        ("cpt_profile.toml", "cpt/synthetic_cpt.csv", {}, "soil.profile"),
    ],
    ids=["motion-file", "bathymetry", "cpt"],
)
def test_a_foreign_file_is_not_echoed(tmp_path, capsys, example, link, changes, key):
    secret = tmp_path / "secret.txt"
    secret.write_text(f"root:{SECRET}:0:0\nx,{SECRET}\ndepth,qc,fs\n0.1,{SECRET},1\n")
    (tmp_path / link).parent.mkdir(exist_ok=True)
    (tmp_path / link).symlink_to(secret)
    deck = write_deck(tmp_path, example, changes)
    message = refused(capsys, ["check", str(deck)], key)
    assert "SECRET" not in message  # not even a part of the line
    assert len(message.splitlines()) <= 2


def test_input_paths_are_taken_from_the_deck_folder(tmp_path, capsys, monkeypatch):
    shutil.copytree(EXAMPLES / "cpt", tmp_path / "cpt")
    deck = write_deck(tmp_path, "cpt_profile.toml", {})
    monkeypatch.chdir(EXAMPLES.parent)  # another folder with no cpt/ of its own
    assert "valid" in warnings_of(capsys, deck)


# --- defect 13: check answers in bounded time ---------------------------------------------
def test_the_steady_solve_stops_at_its_time_budget(tmp_path, capsys, monkeypatch):
    from ploughsim import steady

    monkeypatch.setattr(steady, "STEADY_TIME_BUDGET", 0.0)  # as if every residual were slow
    deck = write_deck(tmp_path, "flat_sand.toml", {})
    refused(capsys, ["check", str(deck)], "no steady towing state", "equilibrium not found")


def test_check_gives_up_at_its_time_limit(tmp_path, capsys, monkeypatch):
    import time

    import ploughsim.cli
    import ploughsim.preconditions

    def never_ending(scenario):
        while True:  # a deck whose model never finishes building
            time.sleep(0.01)

    monkeypatch.setattr(ploughsim.cli, "CHECK_TIME_LIMIT", 0.5)
    monkeypatch.setattr(ploughsim.preconditions, "check_run_preconditions", never_ending)
    deck = write_deck(tmp_path, "flat_sand.toml", {})
    started = time.monotonic()
    refused(capsys, ["check", str(deck)], "not checked", "longer than 0.5 s")
    assert time.monotonic() - started < 10.0
