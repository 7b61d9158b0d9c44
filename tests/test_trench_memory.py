"""The cut-trench profile keeps a bounded window in memory and loses no station.

Reference: the recorded stations themselves (a straight floor z = -0.01 x, so any
interpolated height is known exactly).
"""

from __future__ import annotations

import numpy as np
import pytest

from ploughsim.model.trench import TrenchProfile


def test_a_long_trench_keeps_a_bounded_window_and_streams_every_station():
    trench = TrenchProfile(0.0, 0.0, capacity=1024, kept_length=10.0)
    streamed, stored = [], 0
    for step in range(1, 200_001):  # 2 km at 1 cm a step
        x = 0.01 * step
        trench.record(x, -0.01 * x)
        if step % 500 == 0:  # the results stream reads its new stations every chunk
            stations, floor = trench.stations_since(stored)
            stored = trench.recorded
            streamed.append(stations)
            assert floor == pytest.approx(-0.01 * stations)
    everything = np.concatenate(streamed)
    assert everything.size == 200_001  # the start station and every step's
    assert np.all(np.diff(everything) > 0)
    assert trench._x.size <= 4096  # memory: the window, not the 2 km
    # the floor under the heel, a few metres behind the tip, is the one recorded
    assert trench.floor_height(1995.0) == pytest.approx(-19.95)
    assert trench.start_x == 0.0
    with pytest.raises(IndexError):
        trench.stations_since(0)


def test_stations_not_yet_read_are_never_forgotten():
    trench = TrenchProfile(0.0, 0.0, capacity=64, kept_length=1.0)
    for step in range(1, 10_001):  # 100 m, far beyond the kept metre, read only at the end
        trench.record(0.01 * step, 0.0)
    stations, _ = trench.stations_since(0)
    assert stations.size == 10_001
