"""Commands that need no physics start without it (issue 13, start-up).

``ploughsim --version``, ``presets``, ``schema`` and ``new`` import neither the engine
(Exudyn, MoorDyn) nor MoorPy, scipy.optimize, xarray or matplotlib: before, importing
``ploughsim.cli`` imported all of them through the package's ``__init__`` (3.1 s for
``ploughsim presets`` on this machine, 0.8 s after). Dask still comes in wherever pint
does: pint's compatibility layer imports it when it is installed.
"""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from ploughsim.version import __version__

HEAVY = ("exudyn", "moordyn", "moorpy", "scipy.optimize", "xarray", "matplotlib", "netCDF4")

PROBE = """
import contextlib, io, json, sys
from ploughsim.cli import main
with contextlib.redirect_stdout(io.StringIO()):
    try:
        main({arguments!r})
    except SystemExit:
        pass
print(json.dumps(sorted(name for name in {heavy!r} if name in sys.modules)))
"""


def imported_by(arguments: list[str]) -> list[str]:
    code = PROBE.format(arguments=arguments, heavy=HEAVY)
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True
    )
    return json.loads(done.stdout.strip().splitlines()[-1])


@pytest.mark.parametrize("arguments", [["--version"], ["presets"], ["schema"]])
def test_commands_without_physics_import_no_engine(arguments):
    assert imported_by(arguments) == []


def test_version():
    done = subprocess.run(
        [sys.executable, "-m", "ploughsim.cli", "--version"],
        capture_output=True, text=True, timeout=60, check=True,
    )  # fmt: skip
    assert done.stdout.strip() == f"ploughsim {__version__}"


def test_the_public_api_is_still_there():
    import ploughsim

    assert callable(ploughsim.simulate) and callable(ploughsim.steady_state)
    assert ploughsim.Results.__name__ == "Results"
    with pytest.raises(AttributeError):
        ploughsim.no_such_name  # noqa: B018
