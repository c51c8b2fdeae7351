"""Sizes that grow with an input are checked before anything is allocated.

Before: export at fps 1e7 ran without end, a trajectory spanning 1e9 s asked for
224 GiB of frame times, and a simulation's sample count was not bounded.
"""

from __future__ import annotations

import time

import numpy as np
import pytest

from uvms_pin.errors import SimulationError, UVMSError
from uvms_pin.sim import simulate
from uvms_pin.viz import VisualizationError, export_html
from uvms_pin.viz.sampling import frame_times

import models
from hostile_files import still_trajectory


@pytest.fixture(scope="module")
def uvms():
    return models.uvms()


@pytest.mark.parametrize(("duration", "fps"), [(1.0, 1e7), (1e9, 30.0), (1.0, 1e300)])
def test_too_many_frames_are_refused_at_once(tmp_path, uvms, duration, fps):
    trajectory = still_trajectory(uvms, n=2, duration=duration)
    start = time.perf_counter()
    with pytest.raises(VisualizationError, match=r"exceed the limit of 100,000 frames.*"
                                                 r"max_frames=.*UVMS_MAX_FRAMES"):
        export_html(uvms, trajectory, tmp_path / "page.html", fps=fps)
    assert time.perf_counter() - start < 5.0
    assert not (tmp_path / "page.html").exists()


def test_frame_limit_can_be_raised_or_lowered(monkeypatch):
    t = np.array([0.0, 10.0])
    assert len(frame_times(t, 30.0)) == 301
    with pytest.raises(VisualizationError, match="limit of 300 frames"):
        frame_times(t, 30.0, max_frames=300)
    monkeypatch.setenv("UVMS_MAX_FRAMES", "200")
    with pytest.raises(VisualizationError, match="limit of 200 frames"):
        frame_times(t, 30.0)
    assert len(frame_times(t, 30.0, max_frames=1000)) == 301  # the keyword wins
    monkeypatch.setenv("UVMS_MAX_FRAMES", "lots")
    with pytest.raises(UVMSError, match="UVMS_MAX_FRAMES='lots'.*positive integer"):
        frame_times(t, 30.0)


@pytest.mark.parametrize("method", ["rk4", "adaptive"])
def test_too_many_samples_are_refused_before_the_run(uvms, method):
    start = time.perf_counter()
    with pytest.raises(SimulationError, match=r"1e\+09 s run.*exceed the limit of "
                                              r"10,000,000 samples.*UVMS_MAX_SAMPLES"):
        simulate(uvms, uvms.neutral(), None, 1e9, method=method, dt=0.01, output_dt=0.01)
    assert time.perf_counter() - start < 5.0
    with pytest.raises(SimulationError, match="limit of 10 samples"):
        simulate(uvms, uvms.neutral(), None, 1.0, method=method, output_dt=0.05,
                 max_samples=10)
