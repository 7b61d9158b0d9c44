"""REGRESSION test (not a physics check): canonical runs against their stored histories.

The histories in ``tests/regression/histories`` are this code's own earlier output (see
:mod:`regression.histories`). If a change that moves a channel is intended, rewrite the
histories with ``.venv/bin/python -m tests.regression.histories`` and say in the commit
message which channels moved, by how much and why.

Tolerances rest on a measured spread (``.venv/bin/python -m tests.regression.spread``,
2026-12-18): each case rerun with numpy's SIMD kernels forced down to AVX2 and to the
SSE4 baseline, and OpenBLAS forced to its Haswell (one thread) and Prescott kernels, as
other x86_64 machines would pick them with the same pinned wheels. Largest difference,
as a fraction of each channel's scale: 2.2e-6 for ``flat_sand_heave`` (Newton to 1 N),
at most 1e-8 for every other case. What a real change moves: a 1e-5 relative change of
the skid friction coefficient moves each case by 3.5e-5 to 7e-5. So the tolerance is
1e-5 for the heave case (4.5x its spread, 7x below the friction change) and 1e-6 for the
others (100x their spread, 35x below it): the friction change is caught in every case.

On 2026-12-24 another machine (AMD EPYC, AVX-512, the same pinned wheels) moved the heave
case by 1.7e-5 at 1 N (0.73 N of a 44 kN joint force, within the Newton tolerance): the
spread above had missed what another CPU's own code paths do. The heave case now runs
Newton to 0.01 N (history rewritten): spread 1.4e-6 (OpenBLAS Prescott; the numpy
variants 1e-16), the friction change 7.1e-5, so 1e-5 keeps 7x either way.
"""

from __future__ import annotations

import pytest
from regression import histories

#: Allowed difference, as a fraction of each channel's largest stored value (module docstring).
RELATIVE_TOLERANCE = 1e-6
#: The cases whose measured spread needs more.
CASE_TOLERANCES = {"flat_sand_heave": 1e-5}


@pytest.mark.parametrize("case", sorted(histories.CASES))
def test_canonical_run_matches_its_stored_history(case):
    stored = histories.read(case)
    tolerance = CASE_TOLERANCES.get(case, RELATIVE_TOLERANCE)
    problems = histories.differences(stored, histories.run(case), tolerance)
    assert not problems, f"{case} moved (regression):\n" + "\n".join(problems)


def test_a_real_change_of_1e_5_is_caught():
    """The tolerance still sees a 1e-5 relative change of the skid friction coefficient."""
    import ploughsim

    case = "onshore_field_trial"
    deck, changes = histories.CASES[case]
    scenario = ploughsim.load_scenario(histories.ROOT / deck)
    friction = scenario.deck.plough.skids.friction_coefficient * (1.0 + 1e-5)
    changed = scenario.with_changes({**changes, "plough.skids.friction_coefficient": friction})
    computed = histories.channels(ploughsim.simulate(changed).data)
    assert histories.differences(histories.read(case), computed, RELATIVE_TOLERANCE)
