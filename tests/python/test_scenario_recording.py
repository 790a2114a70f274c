"""The first scenario end to end, its recording read back, and atomic outputs."""

import importlib.util
import os

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.thesis.studies import METHODS
from hydrolink.output import recording
from hydrolink.thesis.presets import preset as thesis_preset

from conftest import ROOT


def _scenario():
    spec = importlib.util.spec_from_file_location("out_of_phase_bump", ROOT / "scenarios" / "out_of_phase_bump.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_scenario_writes_a_recording_that_reads_back(tmp_path, capsys):
    rrd = tmp_path / "bump.rrd"
    assert _scenario().main(["--save", str(rrd), "--preset", "IC-3", "--preset", "unconnected", "--t-end", "1.5"]) == 0
    text = capsys.readouterr().out
    assert "Interconnected IC-3" in text and "Unconnected" in text and "peak roll" in text
    assert rrd.exists() and rrd.with_suffix(".png").stat().st_size > 10_000
    assert not [p for p in os.listdir(tmp_path) if p.endswith(".part")]

    entities = recording.entity_paths(rrd)
    for label in ("IC-3", "unconnected"):
        for e in ("body", "axle", "struts"):
            assert f"/world/{label}/{e}" in entities
        for s in ("roll", "vertical_acceleration", "roll_acceleration", "bounce"):
            assert f"/signals/{label}/body/{s}" in entities
        for side in ("left", "right"):
            for s in ("chamber_I", "chamber_II", "accumulator", "damper_stage", "deflection"):
                assert f"/signals/{label}/strut_{side}/{s}" in entities
    assert "/signals/IC-3_multistage/strut_left/damper_stage" in entities  # beside the fixed-orifice IC-3

    # The values are the run's, in the units the series names state: repeat the run and
    # compare the logged roll angle [mrad] and chamber II pressure [kPa abs].
    scalars = recording.read_scalars(rrd)
    with pytest.warns(hl.ModelValidityWarning, match="cavitation"):  # the study's run, outside its collecting()
        res = hl.simulate(thesis_preset("IC-3"), road=hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase"),
                          t_end=1.5, dt=2e-3, method=METHODS["incompressible"], outputs="all")  # the study's method
    t, roll = scalars["/signals/IC-3/body/roll"]
    np.testing.assert_allclose(t, res.t, atol=1e-9)
    np.testing.assert_allclose(roll, 1e3 * res.roll, rtol=1e-9, atol=1e-9)
    _, p2 = scalars["/signals/IC-3/strut_right/chamber_II"]
    np.testing.assert_allclose(p2, res.p2[:, 1] / 1e3, rtol=1e-9)
    _, stage = scalars["/signals/IC-3/strut_left/damper_stage"]
    assert set(stage) == {1.0}  # the fixed orifice
    _, stage = scalars["/signals/IC-3_multistage/strut_left/damper_stage"]
    assert {1.0, 2.0, 3.0} <= set(stage)  # the multi-stage valve opens over the bump


def test_a_failed_recording_leaves_no_file_and_keeps_the_old_one(tmp_path, monkeypatch):
    rrd = tmp_path / "keep.rrd"
    rrd.write_bytes(b"old")
    res = hl.simulate(hl.preset("IC-1"), t_end=0.1, dt=0.01)

    def boom(*a, **k):
        raise RuntimeError("interrupted")

    monkeypatch.setattr(recording, "_log_run", boom)
    with pytest.raises(RuntimeError, match="interrupted"):
        recording.record_runs(rrd, {"IC-1": res}, "hydrolink_test")
    assert rrd.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["keep.rrd"]
