"""Every towline kind implements the one interface the model and co-simulation use."""

from __future__ import annotations

import pytest

from ploughsim.engine.coupled_towline import CoupledDynamicTowline
from ploughsim.model.towline import (
    CatenaryTowline,
    ElasticTowline,
    TabulatedCatenary,
    TabulatedCatenaryFamily,
    Towline,
)


@pytest.mark.parametrize(
    "kind",
    [ElasticTowline, CatenaryTowline, TabulatedCatenary, TabulatedCatenaryFamily,
     CoupledDynamicTowline],
)  # fmt: skip
def test_every_towline_kind_is_a_towline(kind):
    assert issubclass(kind, Towline)


def test_a_class_without_the_interface_is_not_a_towline():
    class Rope:
        def line_forces(self, p_bridle, v_bridle, p_vessel, v_vessel):
            return None

    assert not issubclass(Rope, Towline)  # no stored_energy
