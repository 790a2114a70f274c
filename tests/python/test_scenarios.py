"""Every scenario script runs and writes its recording and figure; the report writes its
table with every row."""

import importlib.util

import pytest

from conftest import ROOT


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "scenarios" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


@pytest.mark.parametrize("name,extra", [
    ("steady_turn", ["--t-end", "2"]),
    ("lane_change", ["--t-end", "2"]),
    ("in_phase_bump", ["--t-end", "1"]),
    ("right_wheel_step", ["--t-end", "1"]),
    ("transmissibility", ["--points", "5"]),
    ("transmissibility", ["--points", "4", "--no-gravity"]),
    ("static_properties", []),
])
def test_scenario_writes_rrd_and_png(name, extra, tmp_path, capsys):
    rrd = tmp_path / f"{name}.rrd"
    assert _load(name).main(["--save", str(rrd), "--preset", "IC-3", "--preset", "unconnected", *extra]) == 0
    out = capsys.readouterr().out
    assert "Interconnected IC-3" in out and "Unconnected" in out
    assert ("ran IC-3: preset IC-3 with gravity_roll_moment = False" if "--no-gravity" in extra
            else "ran IC-3: preset IC-3 as it is") in out
    assert rrd.stat().st_size > 1000
    assert rrd.with_suffix(".png").stat().st_size > 10_000


def test_reproduction_report(tmp_path):
    assert _load("reproduce_thesis").main(["--out", str(tmp_path), "--no-progress"]) == 0
    text = (tmp_path / "reproduction.md").read_text()
    for needle in ("Table 3.3", "Table 4.1", "Table 4.2", "Table 4.3", "Sec 4.3.1", "Sec 4.3.2", "Sec 4.4", "Sec 4.5",
                   "0.065", "0.038", "0.63", "0.09", "0.062", "gravity roll moment", "## Rankings the text states"):
        assert needle in text, needle
    pngs = list((tmp_path / "reproduction").glob("*.png"))
    assert len(pngs) == 14
    for needle in ("## Two fidelity levels", "Convergence to the thesis model", "hydraulic modes", "cavitating"):
        assert needle in text, needle
    for needle in ("## Chapter 5", "Sec 5.2.2", "Sec 5.3", "Sec 5.4", "Sec 5.5.2", "0.27", "6.3", "1.05"):
        assert needle in text, needle
    assert "s (" in text.splitlines()[5] and "cores" in text  # how long it took and on what


@pytest.mark.parametrize("name,extra", [
    ("multistage_damper", []),
    ("damper_comparison", []),
    ("damper_transmissibility", ["--points", "6"]),
    ("random_road", ["--duration", "8", "--tracks", "correlated"]),
    ("compressible_hydraulics", ["--pipe-segments", "2"]),
])
def test_chapter5_scenarios(name, extra, tmp_path, capsys):
    rrd = tmp_path / f"{name}.rrd"
    assert _load(name).main(["--save", str(rrd), *extra]) == 0
    out = capsys.readouterr().out
    assert "wrote" in out
    assert rrd.stat().st_size > 1000 and rrd.with_suffix(".png").stat().st_size > 10_000
    # what differs from the preset is said: Chapter 5's orifice a_1, the compressible parameters
    if name == "compressible_hydraulics":
        assert "compressible = CompressibleHydraulics(pipe_segments=2)" in out
    else:
        line = next(ln for ln in out.splitlines() if ln.startswith("ran IC-3 fixed: preset IC-3 with"))
        assert "orifice_area = 0.0002 m^2 (preset: 0.0003)" in line
