"""Every scenario script runs and writes its recording and figure; the report writes its
table with every row."""

import importlib.util

import numpy as np
import pytest

import hydrolink as hl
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
    ("harsh_events", ["--t-end", "1"]),
])
def test_scenario_writes_rrd_and_png(name, extra, tmp_path, capsys):
    rrd = tmp_path / f"{name}.rrd"
    assert _load(name).main(["--save", str(rrd), "--preset", "IC-3", "--preset", "unconnected", *extra]) == 0
    out = capsys.readouterr().out
    assert "Interconnected IC-3" in out and "Unconnected" in out
    # The thesis' studies run the thesis' tyre that can pull (hydrolink.thesis.presets), and say so.
    if "--no-gravity" in extra:
        expected = "with gravity_roll_moment = False (preset: True), tyre_lift_off = False"
    else:
        # static properties have no tyre in them; the harsh events run the presets as users get them
        expected = "as it is" if name in ("static_properties", "harsh_events") else "with tyre_lift_off = False (preset: True)"
    assert f"ran IC-3: preset IC-3 {expected}" in out
    assert rrd.stat().st_size > 1000
    assert rrd.with_suffix(".png").stat().st_size > 10_000


def _ours(text):
    """{(section, quantity): the report's "ours" column} of every numeric row."""
    rows = {}
    for line in text.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) == 7 and cells[0].startswith(("Table", "Sec")):
            try:
                rows[(cells[0], cells[1])] = float(cells[3])
            except ValueError:
                pass  # a ranking row: "yes"/"no" and a list of values
    return rows


def test_reproduction_report(tmp_path):
    assert _load("reproduce_thesis").main(["--out", str(tmp_path), "--no-progress"]) == 0
    text = (tmp_path / "reproduction.md").read_text()
    for needle in ("Table 3.3", "Table 4.1", "Table 4.2", "Table 4.3", "Sec 4.3.1", "Sec 4.3.2", "Sec 4.4", "Sec 4.5",
                   "gravity roll moment", "## Rankings the text states", "## Two fidelity levels",
                   "Convergence to the thesis model", "hydraulic modes", "cavitating",
                   "## Chapter 5", "Sec 5.2.2", "Sec 5.3", "Sec 5.4", "Sec 5.5.2"):
        assert needle in text, needle
    pngs = list((tmp_path / "reproduction").glob("*.png"))
    assert len(pngs) == 14
    assert "s (" in text.splitlines()[5] and "cores" in text  # how long it took and on what
    # The "ours" column is what hydrolink computes, not the thesis' number beside it: each
    # checked row is recomputed here independently, and each differs from the thesis' value
    # by more than the printing's rounding (5 significant digits from 1000 up, else 4).
    ours = _ours(text)
    assert len(ours) > 100

    def check(key, expected, thesis):
        rounding = 5e-5 if abs(expected) >= 1000 else 5e-4  # relative, of the printed digits
        assert key in ours, key
        assert abs(expected - thesis) > 2 * rounding * abs(expected), key  # the row tells them apart
        assert ours[key] == pytest.approx(expected, rel=rounding), key

    n_u, pa, g = 4, 101300.0, 9.81  # Table 3.1: four struts per side; Table 3.2's struts
    # Load capacity: 2 N_u struts, each (p_0 - p_a)(A_2 - A_1) at rest (eq 2.51), over g.
    check(("Table 3.3", "load-carrying capacity, Interconnected IC-2"),
          2 * n_u * (1e6 - pa) * (0.02166 - 0.0024) / g, 14110)
    # Steady roll under the 2.5 m/s^2 rounded-step turn and a Chapter 5 peak, run here.
    turn = hl.excitation.rounded_step_acceleration(2.5, 4.0, 0.5)
    for name, label in (("unconnected", "unconnected"), ("IC-3", "Interconnected IC-3")):
        roll = hl.simulate(hl.preset(name), lateral=turn, t_end=8.0, dt=2e-3).roll[-1]
        check(("Sec 4.3.1", f"steady sprung roll, {label}"), roll, 0.065 if name == "unconnected" else 0.038)
    ms = hl.preset("IC-3").replace(orifice_area=2e-4, damper="multistage")
    step = hl.simulate(ms, road=hl.excitation.rounded_step(0.05, 30.0, 0.1, "right"), t_end=4.0, dt=1e-3)
    check(("Sec 5.3", "peak vertical velocity, right-wheel step, IC-3, multi-stage damper"),
          np.abs(step.qd[:, 0]).max(), 0.12)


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
