"""Failure paths seen from Python: partial results on request, Ctrl-C during a sweep, and
outputs that are never half-written (recordings, figures, the reproduction report)."""

import _thread
import importlib.util
import os
import threading
import time

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.thesis import figures, reproduction
from hydrolink.output import plotting, recording

from conftest import ROOT

BUMP = hl.excitation.half_sine(0.05, 0.02, 0.2, "out-of-phase")


def test_a_complete_run_says_so():
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):  # a 0.05 m bump over 0.02 s
        res = hl.simulate(hl.preset("IC-3"), road=BUMP, t_end=0.5, dt=0.01, outputs="all")
    assert res.complete and res.error is None and len(res.t) == 51


def test_too_much_work_partial_is_the_prefix_of_the_full_run():
    cfg = hl.preset("IC-3")
    with pytest.warns(hl.ModelValidityWarning, match="tyre_lift_off"):
        full = hl.simulate(cfg, road=BUMP, t_end=0.5, dt=0.01, method="adams", outputs="all")
    with pytest.raises(hl.SimulationError) as raised:
        hl.simulate(cfg, road=BUMP, t_end=0.5, dt=0.01, max_steps=40, method="adams")
    part = hl.simulate(cfg, road=BUMP, t_end=0.5, dt=0.01, max_steps=40, on_error="partial", method="adams")
    assert not part.complete and "PARTIAL" in repr(part)
    err = part.error
    assert isinstance(err, hl.SimulationError) and err.flag == "CV_TOO_MUCH_WORK" == raised.value.flag
    assert err.t == raised.value.t and list(err.state) == list(raised.value.state) and str(err) == str(raised.value)
    n = len(part.t)
    assert 2 <= n < len(full.t) and part.t[-1] <= err.t < part.t[-1] + 0.01
    for name in ("t", "q", "qd", "qdd", "z", "p1", "p2", "p3", "strut_force", "tyre_force", "damper_stage"):
        np.testing.assert_array_equal(getattr(part, name), getattr(full, name)[:n])  # bit for bit


@pytest.mark.filterwarnings("ignore::hydrolink.ModelValidityWarning")  # a 1e100 m bump, on purpose
def test_an_error_test_failure_is_partial_too():
    # A 1e100 m bump from t = 0.05 s: no step is small enough for CVODE's error test.
    road = hl.excitation.half_sine(1e100, 0.1, 0.05)
    part = hl.simulate(hl.preset("IC-1"), road=road, t_end=0.3, dt=0.01, on_error="partial", method="adams")
    assert part.error.flag == "CV_ERR_FAILURE" and part.error.t == pytest.approx(0.05)
    assert len(part.t) == 6 and np.all(part.q == 0.0)  # at rest until the bump
    assert np.all(np.isfinite(part.error.state))


def test_a_collapsed_gas_volume_at_the_start_gives_an_empty_partial_result():
    part = hl.simulate(hl.preset("unconnected"), q0=[-0.3, 0, 0, 0], on_error="partial")
    assert not part.complete and len(part.t) == 0 and part.q.shape == (0, 4)
    assert part.error.flag == "RHS_DOMAIN" and "gas volume of the left strut" in str(part.error)
    assert "no samples" in repr(part)


def test_on_error_is_validated():
    with pytest.raises(ValueError, match="on_error: expected one of 'raise', 'partial'"):
        hl.simulate(hl.preset("IC-3"), t_end=0.1, on_error="ignore")


CTRL_C = """
import _thread, json, signal, threading, time
import numpy as np
import hydrolink as hl
# Python's own Ctrl-C handler, as at an interactive prompt: a child of a job started in the
# background (`cmd &` in a script) inherits SIGINT ignored, and interrupt_main() then does nothing
signal.signal(signal.SIGINT, signal.default_int_handler)
cfg = hl.preset("IC-2")
freqs = np.linspace(0.3, 12.0, 60)  # to a 1e-9 steady-state tolerance: minutes of work
stops = []
for k in range(3):
    timer = threading.Timer(0.3, _thread.interrupt_main)
    t0 = time.perf_counter()
    timer.start()
    try:
        hl.transmissibility(cfg, freqs, "roll", tolerance=1e-9, progress=False)
    except KeyboardInterrupt:
        stops.append(time.perf_counter() - t0)
    timer.join()
    if k < 2:  # still usable after Ctrl-C; after the last, the interpreter exits at once
        assert hl.transmissibility(cfg, [1.0], "roll", progress=False).converged.all()
print(json.dumps(stops), flush=True)
"""


def test_ctrl_c_stops_a_long_sweep_promptly_and_cleanly():
    # In a child interpreter, so that how it exits is part of the test: the sweep used to
    # go on in C++ after Ctrl-C and the interpreter aborted at exit ("terminate called
    # without an active exception", a core dump) when that thread tried to retake the GIL.
    import json
    import subprocess
    import sys

    p = subprocess.run([sys.executable, "-c", CTRL_C], capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "terminate" not in p.stderr, p.stderr[-2000:]
    stops = json.loads(p.stdout.strip().splitlines()[-1])
    assert len(stops) == 3
    assert max(stops) < 2.0, f"the sweep took {max(stops):.2f} s to stop after Ctrl-C at 0.3 s"


def _no_part_files(folder):
    return not [p for p in os.listdir(folder) if p.endswith(".part")]


def test_an_interrupted_recording_leaves_no_file_and_keeps_the_old_one(tmp_path, monkeypatch):
    tmp_path = tmp_path / "out"  # the XDG config of the autouse fixture lives in tmp_path
    tmp_path.mkdir()
    rrd = tmp_path / "keep.rrd"
    rrd.write_bytes(b"old")
    res = hl.simulate(hl.preset("IC-1"), t_end=0.1, dt=0.01)
    real = recording._log_run

    def interrupted(rec, label, r, i, *more):
        real(rec, label, r, i, *more)  # the file has content by now
        raise KeyboardInterrupt

    monkeypatch.setattr(recording, "_log_run", interrupted)
    with pytest.raises(KeyboardInterrupt):
        recording.record_runs(rrd, {"IC-1": res, "again": res}, "hydrolink_test")
    time.sleep(0.2)  # the SDK writes from its own thread: nothing may appear later either
    assert rrd.read_bytes() == b"old" and os.listdir(tmp_path) == ["keep.rrd"]


@pytest.mark.parametrize("exc", [OSError("disk full"), KeyboardInterrupt()])
def test_a_failed_figure_leaves_no_file_and_keeps_the_old_one(tmp_path, exc):
    tmp_path = tmp_path / "out"  # the XDG config of the autouse fixture lives in tmp_path
    tmp_path.mkdir()
    png = tmp_path / "fig.png"
    png.write_bytes(b"old")
    res = hl.simulate(hl.preset("IC-1"), t_end=0.1, dt=0.01)
    fig = plotting.time_histories({"IC-1": res}, [("roll [rad]", "roll", lambda r: r.roll)], "test")
    real = fig.savefig

    def half_written(path, **kw):
        real(path, **kw)
        with open(path, "r+b") as f:
            f.truncate(100)  # what a crash mid-write would leave
        raise exc

    fig.savefig = half_written
    with pytest.raises(type(exc)):
        plotting.save(fig, png)
    assert png.read_bytes() == b"old" and os.listdir(tmp_path) == ["fig.png"]
    import matplotlib.pyplot as plt
    assert not plt.get_fignums()  # closed even though the write failed
    # a figure that saves replaces the old file whole
    fig = plotting.time_histories({"IC-1": res}, [("roll [rad]", "roll", lambda r: r.roll)], "test")
    plotting.save(fig, png)
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and _no_part_files(tmp_path)


def _reproduce_thesis():
    spec = importlib.util.spec_from_file_location("reproduce_thesis", ROOT / "scenarios" / "reproduce_thesis.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_a_failed_report_leaves_no_file_and_keeps_the_old_one(tmp_path, monkeypatch):
    tmp_path = tmp_path / "out"  # the XDG config of the autouse fixture lives in tmp_path
    tmp_path.mkdir()
    report = tmp_path / "reproduction.md"
    report.write_text("old report\n")

    def failing_compute(progress=False):
        raise hl.SimulationError("a study failed")

    monkeypatch.setattr(reproduction, "compute", failing_compute)
    with pytest.raises(hl.SimulationError):
        _reproduce_thesis().main(["--out", str(tmp_path), "--no-progress"])
    assert report.read_text() == "old report\n" and os.listdir(tmp_path) == ["reproduction.md"]


def test_an_interrupted_report_write_leaves_the_old_one(tmp_path, monkeypatch):
    # The whole pipeline up to the write, with the studies and figures stubbed (they have
    # their own tests), and the write itself interrupted half-way.
    tmp_path = tmp_path / "out"  # the XDG config of the autouse fixture lives in tmp_path
    tmp_path.mkdir()
    report = tmp_path / "reproduction.md"
    report.write_text("old report\n")
    mod = _reproduce_thesis()
    monkeypatch.setattr(reproduction, "compute", lambda progress=False: {"runs": {s: {} for s in mod.studies.PANELS},
                                                                        "curves": {}, "sweeps": {True: {}, False: {}}})
    monkeypatch.setattr(figures, "static_properties_figure", lambda d: None)
    monkeypatch.setattr(plotting, "time_histories", lambda *a: None)
    monkeypatch.setattr(figures, "transmissibility_figure", lambda *a: None)
    monkeypatch.setattr(plotting, "save", lambda fig, path: path)
    monkeypatch.setattr(reproduction, "numbers", lambda d: [])
    monkeypatch.setattr(reproduction, "rankings", lambda d: [])
    monkeypatch.setattr(reproduction, "gravity_verdict", lambda d: {True: 0.1, False: 0.01})
    monkeypatch.setattr(reproduction, "lift_off_runs", lambda d: {})
    monkeypatch.setattr(reproduction, "lift_off_effect", lambda d, push: [])
    monkeypatch.setattr(reproduction, "lift_off_text_rankings", lambda d, push: [])
    real_write = type(report).write_text

    def half_write(self, text, *a, **k):
        real_write(self, text[: len(text) // 2], *a, **k)
        raise KeyboardInterrupt

    monkeypatch.setattr(type(report), "write_text", half_write)
    with pytest.raises(KeyboardInterrupt):
        mod.main(["--out", str(tmp_path), "--no-progress"])
    monkeypatch.undo()
    assert report.read_text() == "old report\n" and os.listdir(tmp_path) == ["reproduction.md"]
