"""simulate_many: the cases of a batch give what each run alone gives, in order.

The reference is :func:`ploughsim.simulate` of each case in this process, one after the
other (a second way of running the same cases): a batch in two worker processes must
equal it bit for bit, since the runs are deterministic and nothing is shared between
cases. A case that raises is reported by index, and the others still complete.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim
from ploughsim.batch import BatchCaseError

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "onshore_field_trial.toml"


def cases(speeds):
    base = ploughsim.load_scenario(EXAMPLE).with_changes({"solver.duration": 1.0})
    return [base.with_changes({"vessel.speed": speed}) for speed in speeds]


def test_a_batch_equals_the_runs_alone_in_order():
    speeds = [300 / 3600, 250 / 3600, 200 / 3600]
    batch = ploughsim.simulate_many(cases(speeds), workers=2)
    assert len(batch) == 3
    for scenario, results in zip(cases(speeds), batch, strict=True):
        alone = ploughsim.simulate(scenario).data
        for name in ("tow_force", "share_depth", "pitch", "skid_arm_joint_force"):
            np.testing.assert_array_equal(results.data[name].values, alone[name].values)
        assert results.data.attrs["deck_sha256"] == alone.attrs["deck_sha256"]
    # different speeds, different steady tows (the rate term): the order is kept
    means = [float(results.data["tow_force"].mean()) for results in batch]
    assert len(set(means)) == 3


def test_a_failing_case_is_named_and_the_others_run():
    good, bad = cases([300 / 3600, 300 / 3600])
    bad = bad.with_changes({"control.target_depth": 0.40})  # check refuses it: no steady start
    with pytest.raises(BatchCaseError, match=r"case 1 .*1 of 2 cases failed"):
        ploughsim.simulate_many([good, bad], workers=1)


def test_a_script_without_the_main_guard_is_told_what_to_do(tmp_path):
    """Spawned workers import the main script again: without ``if __name__ ==
    "__main__":`` each worker would start the batch anew. Python refuses that in the
    worker; the parent then says why in one error, instead of a bare BrokenProcessPool."""
    import subprocess
    import sys

    script = tmp_path / "unguarded.py"
    script.write_text(
        "import ploughsim\n"
        f"base = ploughsim.load_scenario({str(EXAMPLE)!r}).with_changes("
        "{'solver.duration': 0.2})\n"
        "ploughsim.simulate_many([base, base], workers=2)\n"
    )
    done = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, timeout=300, check=False
    )
    assert done.returncode != 0
    assert 'if __name__ == "__main__":' in done.stderr.splitlines()[-1]
