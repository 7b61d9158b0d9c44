"""The recorder takes the engine's last evaluation of the contact and share laws.

Newton's last residual evaluation of a step is at the accepted state, so the loads the
engine computed there are the loads the recorder would compute again. Checked two ways:
every pre-step finds a load evaluated at exactly its state (no fall-back), and a run that
is made to re-evaluate everything gives the same outputs (to round-off of the rotation
conversion). On both of the Exudyn model's load paths: one Python user function per
element (:class:`LastEvaluations` keeps what they saw), and the one compiled loads
function (the state read evaluates the kernel's element outputs once,
:class:`CompiledEvaluations`).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ploughsim
import ploughsim.engine.exudyn_adapter as adapter
from ploughsim.engine.reduced.evaluations import CompiledEvaluations

EXAMPLE = Path(__file__).parent.parent / "examples" / "sandwaves.toml"


@pytest.mark.parametrize("bulk", [False, True], ids=["per-element", "bulk"])
def test_recorded_loads_are_the_engines_own_and_equal_a_fresh_evaluation(monkeypatch, bulk):
    monkeypatch.setattr(adapter, "BULK_LOADS", bulk)
    evaluations = CompiledEvaluations if bulk else adapter.LastEvaluations
    scenario = ploughsim.load_scenario(EXAMPLE).with_changes(
        {"solver.duration": 3.0, "output.record_period": 0.0}  # every step: one row per call
    )
    found = {"hit": 0, "miss": 0}
    matching = evaluations.matching

    def counted(self, *arguments):
        load = matching(self, *arguments)
        found["hit" if load is not None else "miss"] += 1
        return load

    monkeypatch.setattr(evaluations, "matching", counted)
    cached = ploughsim.simulate(scenario).data
    assert found["miss"] == 0 and found["hit"] == 3 * cached.sizes["time"]

    monkeypatch.setattr(evaluations, "matching", lambda self, *arguments: None)
    fresh = ploughsim.simulate(scenario).data
    for name in ("tow_force", "skid_normal_force", "heel_normal_force", "soil_force_static",
                 "skid_friction_force", "share_depth"):  # fmt: skip
        scale = float(np.abs(fresh[name]).max())
        assert float(np.abs(cached[name] - fresh[name]).max()) <= 1e-9 * scale, name
    # a ratio to the work done so far, which starts from zero: compared absolutely
    assert float(np.abs(cached.energy_balance_error - fresh.energy_balance_error).max()) < 1e-9
    assert cached.tow_force.values == pytest.approx(fresh.tow_force.values, rel=1e-12)
