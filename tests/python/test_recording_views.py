"""Every scenario's recording shows what it holds: read back from the .rrd, each view of its
blueprint resolves (as the Rerun viewer resolves filters) to at least one logged entity with
data on the timeline the viewer opens on, and every logged series is in some view. The
scenarios run with the short arguments of tools/viewer_check.py (the real-viewer check)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.output import recording, view_check

from conftest import ROOT


def _tool() -> ModuleType:
    spec = importlib.util.spec_from_file_location("viewer_check", ROOT / "tools" / "viewer_check.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


TOOL = _tool()


@pytest.mark.parametrize("name", list(TOOL.SCENARIOS))
def test_every_view_draws_data_and_every_series_is_shown(name: str, tmp_path: Path) -> None:
    rrd = tmp_path / f"{name}.rrd"
    TOOL.run_scenario(name, rrd, tmp_path)
    assert view_check.problems(rrd) == []
    views = view_check.layout(rrd).views
    assert len(views) >= 2 and views[0].name == "Key"


def test_the_check_finds_what_the_viewer_would_not_draw(tmp_path: Path) -> None:
    """A mid-path wildcard, a view on the wrong origin and a series in no view are found."""
    import rerun as rr
    import rerun.blueprint as rrb

    rrd = tmp_path / "bad.rrd"
    rec = rr.RecordingStream("hydrolink_test_bad")
    bp = rrb.Blueprint(rrb.Grid(
        rrb.TimeSeriesView(name="wildcard", origin="/", contents=["+ /signals/a/p*"]),
        rrb.TimeSeriesView(name="wrong origin", origin="/curves/a"),
        rrb.TimeSeriesView(name="good", origin="/", contents=["+ /signals/a/p1"])), rrb.TimePanel(timeline="time"))
    rec.save(str(rrd), default_blueprint=bp)
    for p in ("signals/a/p1", "signals/a/p2"):
        rec.send_columns(p, indexes=[rr.TimeColumn("time", duration=[0.0, 1.0])], columns=rr.Scalars.columns(scalars=[1.0, 2.0]))
    rec.flush()
    rec.disconnect()
    found = view_check.problems(rrd)
    assert any("'wildcard'" in p and "draws nothing" in p for p in found)
    assert any("'wrong origin'" in p for p in found)
    assert not any("'good'" in p for p in found)
    assert "series /signals/a/p2 is in no view" in found and len(found) == 3


def test_a_view_on_another_timeline_draws_nothing(tmp_path: Path) -> None:
    rrd = recording.record_curves(tmp_path / "c.rrd", {"rate/x": ([0.0, 0.001], [1.0, 2.0], "x [-]", (1, 2, 3))},
                                  "hydrolink_test_curves", "deflection_mm", 1e3)
    assert view_check.problems(rrd) == []
    lay = view_check.layout(rrd)
    assert lay.timeline == "deflection_mm"
    ents = view_check.entities(rrd)
    series = [v for v in lay.views if v.kind == "TimeSeries"]
    assert series and not view_check.drawn(series[0], ents, "time")


def test_curve_points_merging_on_the_timeline_are_refused(tmp_path: Path) -> None:
    with pytest.raises(ValueError, match="scale"):
        recording.record_curves(tmp_path / "c.rrd", {"rate/x": ([0.0, 1e-5], [1.0, 2.0], "x", (1, 2, 3))},
                                "hydrolink_test_curves", "deflection_mm", 1e3)
    assert not (tmp_path / "c.rrd").exists()


def test_round_off_is_shown_as_zero_and_long_runs_are_thinned(tmp_path: Path) -> None:
    res = hl.simulate(hl.preset("IC-3"), t_end=recording.MAX_DISPLAY_SAMPLES * 2.5e-3, dt=1e-3)
    rrd = recording.record_runs(tmp_path / "r.rrd", {"IC-3": res}, "hydrolink_test")
    scalars = recording.read_scalars(rrd)
    t, roll = scalars["/signals/IC-3/body/roll"]
    k = recording.display_stride(len(res.t))
    assert k == 3 and len(t) == len(res.t[::k])
    # At rest without input the roll is round-off of the equilibrium: shown as exactly zero.
    np.testing.assert_array_equal(roll, recording.shown(1e3 * res.roll[::k]))
    assert np.all(roll == 0.0)
    _, p1 = scalars["/signals/IC-3/strut_left/chamber_I"]
    np.testing.assert_allclose(p1, res.p1[::k, 0] / 1e3, rtol=1e-12)
