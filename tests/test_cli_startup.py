"""Start-up of the command line: ``--version``, and commands that load no heavy library.

Each command runs in a fresh interpreter (imports are process-wide) and reports which of
the heavy libraries it loaded. ``--version`` needs none of them; ``schema`` and
``presets`` (which shows each value with its unit) need pint for the deck's quantities,
and pint 0.25.3 itself imports ``dask.base`` when Dask is installed, so Dask is not
asserted absent there.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from ploughsim.version import __version__

HEAVY = ("moorpy", "scipy.optimize", "dask", "exudyn", "xarray", "matplotlib", "moordyn")

PROBE = (
    "import contextlib, io, json, sys\n"
    "from ploughsim.cli import main\n"
    "with contextlib.redirect_stdout(io.StringIO()):\n"
    "    try:\n"
    "        main(sys.argv[1:])\n"
    "    except SystemExit:\n"
    "        pass\n"
    f"print(json.dumps([m for m in {HEAVY!r} if m in sys.modules]))\n"
)


def loaded_by(*arguments: str) -> set[str]:
    done = subprocess.run(
        [sys.executable, "-c", PROBE, *arguments], capture_output=True, text=True, check=True
    )
    return set(json.loads(done.stdout.splitlines()[-1]))


def test_version_prints_the_package_version():
    done = subprocess.run(
        [sys.executable, "-m", "ploughsim.cli", "--version"], capture_output=True, text=True
    )
    assert done.returncode == 0
    assert done.stdout.strip() == f"ploughsim {__version__}"


def test_version_loads_no_heavy_library():
    assert loaded_by("--version") == set()


@pytest.mark.parametrize("arguments", [("schema",), ("presets",), ("presets", "dense-sand")])
def test_deck_commands_load_neither_the_engine_nor_moorpy_nor_scipy_optimize(arguments):
    assert loaded_by(*arguments) <= {"dask"}  # pint's own import (module docstring)
