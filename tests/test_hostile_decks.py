"""Hostile and malformed deck input (issue 11, defects 5, 6, 7 and 10): refused quickly,
in one line naming the key, with exit code 2, no traceback and nothing written.

The commands run in-process (:func:`ploughsim.cli.main`) for speed; the families of
inputs (unit strings with powers and odd characters, nesting depth, huge and tiny
numbers, encodings) are property tests whose every example must finish within a
deadline, because the faults they guard against were hangs as well as tracebacks.
"""

from __future__ import annotations

import contextlib
import io
import math
import time
import tomllib
from datetime import timedelta
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_cpt import _ags

import ploughsim
from ploughsim.build import build_plough_model
from ploughsim.calibration import TowLogError, read_tow_log
from ploughsim.cli import main
from ploughsim.deck.loader import DeckError, validate_raw
from ploughsim.deck.toml_writer import dumps
from ploughsim.soil.cpt import CPTError, read_cpt_ags4, read_cpt_csv
from ploughsim.units import to_si

EXAMPLE = Path("examples/flat_sand.toml")
EXAMPLE_TEXT = EXAMPLE.read_text()
HOSTILE = settings(
    max_examples=40,
    deadline=timedelta(seconds=3),
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)

#: Keys of each kind, to put hostile values under.
LENGTH_KEYS = ["towline.length", "plough.share.height", "seabed.water_depth"]
FORCE_KEYS = ["towline.axial_stiffness"]
#: Lengths that must be positive (a tiny one is refused by a check that names it).
BOUNDED_LENGTH_KEYS = ["towline.length", "control.target_depth"]


def _raw_with(dotted: str, value) -> dict:
    raw = tomllib.loads(EXAMPLE_TEXT)
    target = raw
    *parents, leaf = dotted.split(".")
    for key in parents:
        target = target.setdefault(key, {})
    target[leaf] = value
    return raw


def _refusal(raw: dict) -> DeckError:
    """The DeckError of a raw deck, from validation or from building the model."""
    with pytest.raises(DeckError) as error:
        build_plough_model(ploughsim.Scenario(validate_raw(raw)))
    return error.value


def _cli(arguments: list[str]) -> tuple[int, str, str]:
    """Run the command in-process: (exit code, stdout, stderr); a traceback fails the test."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(arguments)
    return code, out.getvalue(), err.getvalue()


def _assert_refused(arguments: list[str], *words: str) -> str:
    """The command exits 2 with one line on stderr holding every word; returns the line."""
    started = time.perf_counter()
    code, _, err = _cli(arguments)
    assert code == 2, err
    assert len(err.strip().splitlines()) == 1, err
    assert "Traceback" not in err
    for word in words:
        assert word in err, err
    assert time.perf_counter() - started < 10.0
    return err


def _deck(tmp_path: Path, dotted: str, value, name: str = "deck.toml") -> Path:
    path = tmp_path / name
    path.write_text(dumps(_raw_with(dotted, value)), encoding="utf-8")
    return path


# --- defect 5: file problems and overflow, in the deck and units layer ------------------


def test_a_deck_that_is_not_utf8_is_refused(tmp_path):
    deck = tmp_path / "latin1.toml"
    deck.write_bytes(EXAMPLE_TEXT.replace("dense sand", "Sand für Pflüge").encode("latin-1"))
    _assert_refused(["check", str(deck)], "not UTF-8", "line 1")


@pytest.mark.parametrize("command", ["run", "check", "geometry"])
def test_a_folder_as_deck_is_refused(tmp_path, command):
    out = tmp_path / "out"
    arguments = [command, "examples"] + (["--out", str(out)] if command != "check" else [])
    _assert_refused(arguments, "is a folder", "flat_sand.toml")
    assert not out.exists()


def test_a_missing_deck_is_refused(tmp_path):
    out = tmp_path / "out"
    _assert_refused(["run", str(tmp_path / "none.toml"), "--out", str(out)], "no such deck")
    assert not out.exists()


def test_deeply_nested_junk_is_refused_without_a_recursion_traceback(tmp_path):
    deck = tmp_path / "nested.toml"
    deck.write_text(EXAMPLE_TEXT + "junk = " + "[" * 100_000 + "]" * 100_000 + "\n")
    _assert_refused(["check", str(deck)], "nested")


@pytest.mark.parametrize(
    ("value", "words"),
    [
        (int("9" * 400), ["towline.length", "400-digit"]),
        ("2**2000 m", ["towline.length", "power"]),
        ("1e400 m", ["towline.length", "finite"]),
    ],
)
def test_overflowing_numbers_are_refused_naming_the_key(tmp_path, value, words):
    _assert_refused(["check", str(_deck(tmp_path, "towline.length", value))], *words)


def test_a_utf8_byte_order_mark_is_accepted(tmp_path):
    deck = tmp_path / "bom.toml"
    deck.write_bytes(b"\xef\xbb\xbf" + EXAMPLE_TEXT.encode())
    assert ploughsim.load_scenario(deck).sha256 == ploughsim.load_scenario(EXAMPLE).sha256


def test_a_tow_log_header_unit_with_a_power_is_refused(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("depth [m],speed [2**2000 m],tow_force [kN]\n1.5,0.1,300\n")
    with pytest.raises(TowLogError, match="'speed'.*2\\*\\*2000 m.*power"):
        read_tow_log(log)
    err = _assert_refused(
        ["calibrate", str(EXAMPLE), str(log), "--out", str(tmp_path / "fit")], "speed"
    )
    assert "2**2000" in err
    assert not (tmp_path / "fit").exists()


# --- defect 6: CPU exhaustion from short strings --------------------------------------


@pytest.mark.parametrize("key", LENGTH_KEYS)
def test_a_tower_of_powers_in_a_deck_quantity_is_refused_at_once(key):
    started = time.perf_counter()
    error = _refusal(_raw_with(key, "9**9**9 m"))
    assert [name for name, _ in error.problems] == [key]
    assert time.perf_counter() - started < 2.0


def test_a_tower_of_powers_in_a_tow_log_cpt_or_ags4_header_is_refused(tmp_path):
    log = tmp_path / "log.csv"
    log.write_text("depth [m],speed [m/s],tow_force [9**9**9 kN]\n1.5,0.1,300\n")
    with pytest.raises(TowLogError, match="tow_force"):
        read_tow_log(log)
    cpt = tmp_path / "cpt.csv"
    cpt.write_text("depth [m],qc [9^9^9 MPa],fs [kPa]\n0.5,5,25\n1.0,8,40\n")
    with pytest.raises(CPTError, match="qc.*power"):
        read_cpt_csv(cpt)
    with pytest.raises(CPTError, match="fs.*power"):
        read_cpt_ags4(_ags(tmp_path / "site.ags", fs_unit="9**9**9 kPa"))


def test_a_100_kb_quantity_string_is_refused_at_once():
    started = time.perf_counter()
    error = _refusal(_raw_with("towline.length", "1" * 100_000 + " m"))
    assert error.problems[0][0] == "towline.length"
    assert "too long" in str(error) and len(str(error)) < 300
    assert time.perf_counter() - started < 2.0


# --- defect 7: silently wrong values ----------------------------------------------------


@pytest.mark.parametrize(
    ("key", "value", "suggestion"),
    [
        ("towline.length", "1,5 m", "'1.5 m'"),
        ("control.target_depth", "0,8 m", "'0.8 m'"),
        ("towline.axial_stiffness", "2,5 MN", "'2.5 MN'"),
        ("towline.length", "1,000 m", "decimal point"),
    ],
)
def test_a_decimal_comma_is_refused_with_the_decimal_point_suggested(key, value, suggestion):
    error = _refusal(_raw_with(key, value))
    assert error.problems[0][0] == key
    assert suggestion in error.problems[0][1]


@pytest.mark.parametrize("character", ["\u202e", "\x00", "\u200b", "\t", "\u2028"])
def test_invisible_characters_in_a_quantity_are_refused(tmp_path, character):
    deck = _deck(tmp_path, "towline.length", f"25{character}0 m")
    _assert_refused(["check", str(deck)], "towline.length", f"U+{ord(character):04X}")


def test_a_boolean_for_a_count_is_refused(tmp_path):
    deck = _deck(tmp_path, "plough.heel.contact_points", True)
    _assert_refused(["check", str(deck)], "plough.heel.contact_points", "boolean")


def test_a_unit_on_a_ratio_is_refused():
    raw = tomllib.loads(Path("examples/sandwaves.toml").read_text())
    raw["seabed"]["sandwaves"][0]["asymmetry"] = "30 deg"
    error = _refusal(raw)
    assert error.problems == [("seabed.sandwaves[0].asymmetry", error.problems[0][1])]
    assert "bare number" in error.problems[0][1]


# --- defect 10: messages that name the wrong key ---------------------------------------


def test_a_huge_share_height_is_reported_under_height():
    error = _refusal(_raw_with("plough.share.height", "1e30 m"))
    assert [key for key, _ in error.problems] == ["plough.share.height"]


def test_a_misspelt_key_gets_a_suggestion_instead_of_the_discriminator_message(tmp_path):
    deck = tmp_path / "prese.toml"
    deck.write_text(EXAMPLE_TEXT.replace('preset = "dense-sand"', 'prese = "dense-sand"'))
    err = _assert_refused(["check", str(deck)], "soil.prese", "did you mean 'preset'?")
    assert "discriminator" not in err
    error = _refusal(_raw_with("vessel.sped", "300 m/h"))
    assert error.problems == [("vessel.sped", error.problems[0][1])]
    assert "did you mean 'speed'?" in error.problems[0][1]


def test_a_huge_cylinder_pin_is_named_without_nan():
    for value in (["1e30 m", 0.0, 0.0], ["60 m", 0.0, 0.0]):
        error = _refusal(_raw_with("plough.skids.cylinder_body_pin", value))
        assert error.problems[0][0] == "plough.skids.cylinder_body_pin"
        assert "nan" not in str(error)


def test_a_range_error_shows_the_value_in_the_unit_of_the_limit():
    error = _refusal(_raw_with("vessel.speed", "300 km/h"))
    assert error.problems[0][0] == "vessel.speed"
    assert "at most 1 m/s" in error.problems[0][1] and "83.33 m/s" in error.problems[0][1]


def test_a_range_error_on_a_count_states_the_range():
    error = _refusal(_raw_with("plough.heel.contact_points", 12))
    assert error.problems == [("plough.heel.contact_points", "must be at most 9, got 12")]


# --- families ---------------------------------------------------------------------------

_UNIT_WORDS = st.sampled_from(["m", "km", "N", "kN", "s", "kg", "t", "deg", "e", "m/s"])
_NUMBERS = st.sampled_from(["9", "2", "10", "1e3", "0.5", "(9)", "((2))", "-1"])
_POWER_SIGNS = st.sampled_from(["**", "^", " ** ", " ^ "])


@st.composite
def _power_strings(draw) -> str:
    """A number raised to a power, chained or bracketed powers, or a big unit exponent."""
    sign = draw(_POWER_SIGNS)
    kind = draw(st.integers(0, 3))
    if kind == 0:  # a tower: 9**9**9
        count = draw(st.integers(2, 6))
        body = sign.join(draw(_NUMBERS) for _ in range(count))
    elif kind == 1:  # bracketed nesting: ((9)^9)^9
        body = draw(_NUMBERS)
        for _ in range(draw(st.integers(1, 8))):
            body = f"({body}){sign}{draw(_NUMBERS)}"
    elif kind == 2:  # a number to a power, with a unit
        body = f"{draw(_NUMBERS)}{sign}{draw(st.integers(10, 10**6))}"
    else:  # a unit to a large, fractional or chained power
        exponent = draw(st.sampled_from(["99", "1.5", "2**2", "9^9", "(9)"]))
        body = f"1 {draw(_UNIT_WORDS)}{sign}{exponent}"
    return f"{body} {draw(_UNIT_WORDS)}"


@HOSTILE
@given(key=st.sampled_from(LENGTH_KEYS + FORCE_KEYS), text=_power_strings())
def test_powers_in_quantities_are_refused_naming_the_key(key, text):
    error = _refusal(_raw_with(key, text))
    assert error.problems[0][0] == key, error


@HOSTILE
@given(
    text=st.text(
        alphabet=st.sampled_from(list("0123456789.eE+-*/^() ,mkNs_")) | st.characters(),
        max_size=300,
    )
)
def test_any_string_is_converted_or_refused_quickly(text):
    try:
        number = to_si(text, "length")
    except ValueError as error:
        assert "\n" not in str(error) and len(str(error)) < 400
    else:
        assert math.isfinite(number)


@HOSTILE
@given(
    key=st.sampled_from(LENGTH_KEYS),
    character=st.characters(categories=["Cc", "Cf", "Zl", "Zp"]).filter(lambda c: c != " "),
    position=st.integers(0, 4),
)
def test_invisible_characters_anywhere_in_a_quantity_are_refused(key, character, position):
    text = "2.5 m"
    error = _refusal(_raw_with(key, text[:position] + character + text[position:]))
    assert error.problems[0][0] == key
    assert f"U+{ord(character):04X}" in error.problems[0][1]


@HOSTILE
@given(
    depth=st.integers(17, 3000),
    brackets=st.sampled_from([("[", "]"), ("{a = ", "}"), ("[{b = ", "}]")]),
)
def test_nesting_of_any_depth_is_refused_in_one_line(tmp_path_factory, depth, brackets):
    opening, closing = brackets
    deck = tmp_path_factory.mktemp("nesting") / "deck.toml"
    deck.write_text(EXAMPLE_TEXT + "junk = " + opening * depth + "1" + closing * depth + "\n")
    _assert_refused(["check", str(deck)], "nest")


_OVERFLOWING = st.one_of(
    st.integers(309, 4000).map(lambda exponent: f"1e{exponent} m"),
    st.integers(309, 4000).map(lambda exponent: f"-1e{exponent} km"),
    st.integers(20, 4000).map(lambda digits: int("7" * digits)),
    st.sampled_from([math.inf, -math.inf, math.nan, "nan m", "inf m", "1e308 km"]),
)
_TINY = st.one_of(
    st.integers(324, 4000).map(lambda exponent: f"1e-{exponent} m"),
    st.sampled_from([0.0, -0.0, 5e-324, "0 m", "-0.0 mm"]),
)


@HOSTILE
@given(
    key_and_value=st.one_of(
        st.tuples(st.sampled_from(BOUNDED_LENGTH_KEYS), _OVERFLOWING | _TINY),
        # finite but far too large: refused by the depth's own check against the share
        st.tuples(
            st.just("control.target_depth"),
            st.integers(20, 190).map(lambda digits: "7" * digits + "0 km"),
        ),
    )
)
def test_huge_and_tiny_numbers_are_refused_naming_the_key(key_and_value):
    key, value = key_and_value
    error = _refusal(_raw_with(key, value))
    assert key in [name for name, _ in error.problems], error
    assert "nan m to nan m" not in str(error)


@HOSTILE
@given(
    encoding=st.sampled_from(["latin-1", "cp1252", "utf-16", "utf-16-be", "utf-32", "cp500"]),
    insert=st.binary(min_size=1, max_size=4).filter(lambda data: b"\n" not in data),
)
def test_decks_in_other_encodings_are_refused_in_one_line(tmp_path_factory, encoding, insert):
    deck = tmp_path_factory.mktemp("encoding") / "deck.toml"
    text = EXAMPLE_TEXT.replace("dense sand", "Sand für Pflüge")
    deck.write_bytes(text.encode(encoding) + b"\n# " + insert + b"\xff\n")
    _assert_refused(["check", str(deck)])


def _dotted_keys(section: dict, prefix: str = "") -> list[str]:
    keys = []
    for key, value in section.items():
        keys.append(prefix + key)
        if isinstance(value, dict):
            keys.extend(_dotted_keys(value, f"{prefix}{key}."))
    return keys


#: Every key of the example deck with its presets merged, to put junk under.
EVERY_KEY = sorted(_dotted_keys(ploughsim.load_scenario(EXAMPLE).deck.model_dump(mode="python")))
_JUNK = st.recursive(
    st.one_of(
        st.booleans(),
        st.integers(-(10**40), 10**40),
        st.floats(),
        st.text(max_size=20),
        st.sampled_from(["1,5 m", "30 deg", "9**9 m", "1e30 m", "-1 m", "kN", "", "\u202e1 m"]),
    ),
    lambda children: (
        st.lists(children, max_size=3) | st.dictionaries(st.text(max_size=6), children, max_size=3)
    ),
    max_leaves=6,
)


@HOSTILE
@given(key=st.sampled_from(EVERY_KEY), junk=_JUNK)
def test_junk_under_any_key_is_accepted_or_refused_with_printable_keys(key, junk):
    try:
        validate_raw(_raw_with(key, junk))
    except DeckError as error:
        text = str(error)
        assert all(line.isprintable() for line in text.splitlines()), text
        assert "(deck)" not in text or key.count(".") == 0, text


def test_output_to_a_closed_pipe_is_not_a_traceback():
    """``ploughsim presets | head -1``: the reader leaves early; before, a BrokenPipeError
    traceback. The pipe's reading end is closed before the command starts, so the first
    write that reaches it fails, whatever the buffering."""
    import os
    import subprocess
    import sys

    read_end, write_end = os.pipe()
    os.close(read_end)
    try:
        done = subprocess.run(
            [sys.executable, "-c", "import sys; from ploughsim.cli import main; "
             "sys.exit(main(['presets']))"],
            stdout=write_end, stderr=subprocess.PIPE, timeout=120, check=False,
        )  # fmt: skip
    finally:
        os.close(write_end)
    assert b"Traceback" not in done.stderr
    assert done.returncode == 0
