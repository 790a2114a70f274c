"""The `hydrolink` command (python/hydrolink/cli.py): each subcommand on a shipped vehicle
and a file, help texts, and the exit codes 0 ok, 2 bad input, 1 failed run."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import tomllib
from pathlib import Path
from typing import Dict, List

import numpy as np
import pytest

import hydrolink as hl
from hydrolink import cli
from hydrolink import manoeuvres as mn
from hydrolink import vehicle_file as vf

# The runs here compare results or exercise tools; their findings are test_validity's.
pytestmark = pytest.mark.usefixtures("collect_findings")

ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "roads"


def test_console_entry_point_is_declared() -> None:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    assert project["scripts"]["hydrolink"] == "hydrolink.cli:main"
    assert {"info", "run", "sweep", "check"} <= set(cli.SUBCOMMANDS)


def test_help_has_examples(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["--help"]) == 0
    assert "examples:" in capsys.readouterr().out
    for name in cli.SUBCOMMANDS:
        assert cli.main([name, "--help"]) == 0
        out = capsys.readouterr().out
        assert "examples:" in out and f"hydrolink {name}" in out


def test_info_full_and_roll_plane(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["info", "truck"]) == 0
    out = capsys.readouterr().out
    assert "layout custom" in out and "warp" in out and "front axle bounce" in out and "RR" in out
    assert cli.main(["info", str(vf.VEHICLE_DIR / "IC-3.toml")]) == 0
    out = capsys.readouterr().out
    assert "roll stiffness" in out and "axle roll" in out


def test_check_ok_and_bad(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["check", "offroad-x"]) == 0
    assert "ok" in capsys.readouterr().out
    bad = tmp_path / "bad.toml"
    bad.write_text((vf.VEHICLE_DIR / "truck.toml").read_text().replace('gas_volume = "2.5 L"', 'gas_volume = "2.5 bar"'))
    assert cli.main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "bad.toml:" in err and "strut.rear.gas_volume" in err and "2.5 bar" in err and "m^3" in err
    assert cli.main(["check", str(tmp_path / "missing.toml")]) == 2
    assert cli.main(["check"]) == 2  # argparse: VEHICLE missing


def test_run_writes_recording_and_png(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run.rrd"
    assert cli.main(["run", "offroad-x", "--road", "twist", "--t-end", "1.0", "--dt", "0.01", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    assert "strut deflection RR" in text and "wrote" in text
    assert out.stat().st_size > 1000 and out.with_suffix(".png").stat().st_size > 10_000


def test_run_bad_input_and_failure(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                   capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["run", "IC-3", "--manoeuvre", "braking", "--out", str(tmp_path / "x.rrd")]) == 2
    assert "longitudinal" in capsys.readouterr().err
    assert cli.main(["run", "truck", "--out", str(tmp_path / "x.rrd")]) == 2  # no input at all
    assert cli.main(["run", "truck", "--road", "bump", "--t-end", "-1", "--out", str(tmp_path / "x.rrd")]) == 2
    assert cli.main(["run", "truck", "--road", "gravel"]) == 2
    assert "'gravel' is neither one of none, bump, twist, random nor a file (no such file)" in capsys.readouterr().err

    def fail(*args: object, **kwargs: object) -> None:
        e = hl.SimulationError("CVODE failed at t = 0.1 s")
        e.t, e.flag, e.state = 0.1, "CV_TOO_MUCH_WORK", []
        raise e
    monkeypatch.setattr(cli, "simulate", fail)
    assert cli.main(["run", "truck", "--road", "bump", "--out", str(tmp_path / "x.rrd")]) == 1
    assert "the run failed" in capsys.readouterr().err
    assert not (tmp_path / "x.rrd").exists()


def test_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "sweep.png"
    assert cli.main(["sweep", "IC-3", "--mode", "roll", "--linear", "--points", "6", "--out", str(png)]) == 0
    assert "sprung T_roll" in capsys.readouterr().out and png.stat().st_size > 10_000
    assert cli.main(["sweep", "IC-3", "--mode", "pitch", "--linear"]) == 2
    assert "needs a full vehicle" in capsys.readouterr().err


@pytest.mark.parametrize("name, mode", [("truck", "roll"), ("truck", "warp"), ("tri-axle", "pitch")])
def test_sweep_of_a_full_vehicle_file(name: str, mode: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    # The time-integrated sweep of a shipped full vehicle (two axles and three): its table is
    # hl.transmissibility's.
    png = tmp_path / f"{name}_{mode}.png"
    args = ["sweep", name, "--mode", mode, "--points", "3", "--f-min", "0.8", "--f-max", "6", "--out", str(png)]
    assert cli.main(args) == 0
    out = capsys.readouterr().out
    assert f"sprung T_{mode}" in out and png.stat().st_size > 10_000
    tr = hl.transmissibility(cli._load(name), np.geomspace(0.8, 6.0, 3), mode, chain_length=8, progress=False)
    for f, s, u in zip(tr.freq, tr.sprung, tr.unsprung):
        assert f"{f:.6g}" in out and f"{s:.6g}" in out and f"{u:.6g}" in out, (f, s, u)


# -- every manoeuvre of scenarios/full_vehicle.py on the example vehicles, CLI and Python ----------

def _printed_peaks(text: str) -> Dict[str, float]:
    """The peak table ``hydrolink run`` printed: row name -> value."""
    lines = text.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("peak |.|")) + 2
    out: Dict[str, float] = {}
    for line in lines[start:]:
        if line.startswith("wrote "):
            break
        name, value, _unit = line.rsplit(None, 2)
        out[name.strip()] = float(value)
    return out


def _python_peaks(res: hl.FullResult) -> Dict[str, float]:
    """The same peaks computed here from a run made in Python."""
    out = {"bounce": 1e3 * float(np.abs(res.bounce).max()), "pitch": math.degrees(float(np.abs(res.pitch).max())),
           "roll": math.degrees(float(np.abs(res.roll).max()))}
    for i, s in enumerate(hl.full_vehicle.STATIONS):
        out[f"tyre force over static {s}"] = float(np.abs(res.tyre_force[:, i]).max()) / 1e3
        out[f"strut deflection {s}"] = 1e3 * float(np.abs(res.z[:, i]).max())
    return out


def _agree(printed: Dict[str, float], computed: Dict[str, float]) -> None:
    assert printed.keys() == computed.keys()
    for k, v in computed.items():  # the table prints 6 significant digits
        assert printed[k] == pytest.approx(v, rel=1e-5, abs=1e-9), k


#: Simulated time per manoeuvre: long enough for its event (combined brakes from 2 s, the
#: lane change peaks at 1.3 s), short enough for the suite.
T_END = {"braking": 2.0, "acceleration": 2.0, "turn": 2.0, "lane-change": 2.5, "combined": 3.0, "twist": 2.0,
         "bump": 2.0, "random": 2.0}
#: What each manoeuvre must move (peak row, at least): the run did not come out at rest.
MOVES = {"braking": ("pitch", 0.1), "acceleration": ("pitch", 0.05), "turn": ("roll", 0.3), "lane-change": ("roll", 0.3),
         "combined": ("pitch", 0.1), "twist": ("strut deflection FL", 5.0), "bump": ("strut deflection FL", 5.0),
         "random": ("bounce", 0.5)}


def test_every_scenario_manoeuvre_has_a_time_and_a_check() -> None:
    assert set(T_END) == set(MOVES) == set(mn.MANOEUVRES)
    from hydrolink.thesis import layouts  # scenarios/full_vehicle.py's choices
    assert tuple(layouts.MANOEUVRES) == mn.MANOEUVRES


@pytest.mark.parametrize("vehicle", ["truck", "offroad-x"])
@pytest.mark.parametrize("name", mn.MANOEUVRES)
def test_example_vehicles_run_every_manoeuvre_from_the_cli_and_python(
        vehicle: str, name: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run.rrd"
    argv = ["run", vehicle, "--manoeuvre", name, "--t-end", str(T_END[name]), "--dt", "0.01", "--out", str(out)]
    assert cli.main(argv) == 0
    printed = _printed_peaks(capsys.readouterr().out)
    assert out.stat().st_size > 1000 and out.with_suffix(".png").stat().st_size > 10_000
    inputs, _ = mn.manoeuvre(name, speed=20.0)  # the same run, as a Python user writes it
    res = hl.simulate(hl.load_vehicle(vehicle), t_end=T_END[name], dt=0.01, **inputs)
    _agree(printed, _python_peaks(res))
    row, least = MOVES[name]
    assert printed[row] > least


def test_the_console_script_in_a_subprocess(tmp_path: Path) -> None:
    script = Path(sys.executable).parent / "hydrolink"
    if not script.is_file():
        pytest.skip(f"no console script beside {sys.executable} (the package is not installed)")
    out = tmp_path / "bump.rrd"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))  # the hydrolink this test imports
    done = subprocess.run([str(script), "run", "offroad-x", "--manoeuvre", "bump", "--t-end", "1.5", "--dt", "0.01",
                           "--out", str(out)], capture_output=True, text=True, timeout=120, env=env)
    assert done.returncode == 0, done.stderr
    with hl.validity.collecting():
        res = hl.simulate(hl.load_vehicle("offroad-x"), t_end=1.5, dt=0.01, **mn.manoeuvre("bump", speed=20.0)[0])
    _agree(_printed_peaks(done.stdout), _python_peaks(res))
    assert out.is_file() and out.with_suffix(".png").is_file()


# -- road and manoeuvre files ---------------------------------------------------------------------

def _run(capsys: pytest.CaptureFixture[str], tmp_path: Path, *args: str) -> Dict[str, float]:
    assert cli.main(["run", *args, "--dt", "0.01", "--out", str(tmp_path / "f.rrd")]) == 0
    return _printed_peaks(capsys.readouterr().out)


def test_a_csv_road_and_a_csv_manoeuvre_as_from_python(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    road, manoeuvre = DATA / "road_distance.csv", DATA / "manoeuvre.csv"
    printed = _run(capsys, tmp_path, "truck", "--road", str(road), "--speed", "24", "--manoeuvre", str(manoeuvre))
    truck = hl.load_vehicle("truck")
    inputs, t_end = mn.road_file(road, truck, speed=24.0)
    assert t_end == pytest.approx(100.0 / 24.0)  # the front wheels reach the profile's end
    accel, t_accel = mn.manoeuvre_file(manoeuvre)
    assert t_accel == pytest.approx(2.0) and set(accel) == {"longitudinal", "lateral"}
    res = hl.simulate(truck, t_end=t_end, dt=0.01, **inputs, **accel)
    _agree(printed, _python_peaks(res))
    assert printed["pitch"] > 0.1 and printed["roll"] > 0.1
    # the rear wheels meet the front's road wheelbase / speed (4.8 m / 24 m/s, 20 samples) later
    k = 20
    assert truck.wheelbase / 24.0 == pytest.approx(k * 0.01)
    np.testing.assert_allclose(res.road[k:, 2:], res.road[:-k, :2], atol=1e-9)


def test_an_opencrg_road_is_sampled_at_each_axles_tyre_tracks(tmp_path: Path,
                                                              capsys: pytest.CaptureFixture[str]) -> None:
    pytest.importorskip("pyopencrg")
    crg = DATA / "sine_ldfi.crg"
    printed = _run(capsys, tmp_path, "truck", "--road", str(crg), "--speed", "10")
    truck = hl.load_vehicle("truck")  # tyres at +-1.0 m front, +-0.9 m rear
    inputs, t_end = mn.road_file(crg, truck, speed=10.0)
    assert t_end == pytest.approx(4.0) and "rear_road" in inputs
    res = hl.simulate(truck, t_end=t_end, dt=0.01, **inputs)
    _agree(printed, _python_peaks(res))

    def z(u: np.ndarray, v: float) -> np.ndarray:  # the surface tests/data/roads/make_files.py wrote
        return 0.01 * np.sin(2 * np.pi * u / 8.0) + 0.005 * v

    def on_grid(u: np.ndarray) -> np.ndarray:  # the grid's cross sections (between them: interpolated)
        return np.isclose(np.mod(u + 0.25, 0.5), 0.25, rtol=0.0, atol=1e-9)

    u, wb = 10.0 * res.t, truck.wheelbase
    front, rear = on_grid(u), on_grid(u - wb) & (u >= wb)
    assert front.sum() > 60 and rear.sum() > 60
    np.testing.assert_allclose(res.road[front, 0], z(u[front], 1.0), atol=1e-12)
    np.testing.assert_allclose(res.road[front, 1], z(u[front], -1.0), atol=1e-12)
    np.testing.assert_allclose(res.road[rear, 2], z(u[rear] - wb, 0.9), atol=1e-12)
    np.testing.assert_allclose(res.road[rear, 3], z(u[rear] - wb, -0.9), atol=1e-12)
    np.testing.assert_allclose(res.road[u < truck.wheelbase, 2], z(0.0, 0.9), atol=1e-12)  # still at the start
    assert _run(capsys, tmp_path, "offroad-x", "--road", str(crg), "--road-increment", "0.25")["bounce"] > 1.0


def test_units_of_a_road_file_given_on_the_command_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    f = tmp_path / "bare.csv"
    f.write_text("distance, left, right\n0, 0, 0\n10, 0, 0\n10.5, 40, 0\n30, 40, 0\n")
    printed = _run(capsys, tmp_path, "IC-3", "--road", str(f), "--road-units", "distance=m, left=mm,right=mm")
    res = hl.simulate(hl.preset("IC-3"), road=mn.road_file(f, hl.preset("IC-3"), 20.0,
                                                             {"distance": "m", "left": "mm", "right": "mm"})[0]["road"],
                      t_end=1.5, dt=0.01)
    assert printed["roll"] == pytest.approx(math.degrees(float(np.abs(res.roll).max())), rel=1e-5)
    assert printed["roll"] > 0.1  # 40 mm under the left wheels from 0.5 s
    t = tmp_path / "t_ms.csv"
    t.write_text("time [ms], a_y\n0, 0\n500, 0.2\n2000, 0.2\n")
    assert _run(capsys, tmp_path, "offroad-x", "--manoeuvre", str(t), "--manoeuvre-units", "a_y=g")["roll"] > 0.5


@pytest.mark.parametrize("args, message", [
    (["--road", "{tmp}/none.csv"], "--road: '{tmp}/none.csv' is neither one of none, bump, twist, random nor a file"),
    (["--road", "{tmp}"], "(a directory)"),
    (["--road", "{tmp}/bad.csv"], "{tmp}/bad.csv, line 3: column 'left [mm]': 'abc' is not a number"),
    (["--road", "{tmp}/bad.csv", "--road-units", "x"], "--road-units: 'x' in 'x'; expected COLUMN=UNIT"),
    (["--road", "{tmp}/bad.csv", "--road-units", "lefft=mm"], "units: unknown column 'lefft'"),
    (["--road", "bump", "--road-units", "x=m"], "--road-units, --road-increment: read a road file; --road is 'bump'"),
    (["--road", "{tmp}/bad.csv", "--road-increment", "0.1"], "increment: samples the OpenCRG surfaces only"),
    (["--manoeuvre", "turn", "--manoeuvre-units", "a_y=g"], "--manoeuvre-units: reads a manoeuvre CSV"),
    (["--road", "bump", "--manoeuvre", "twist"], "--road bump and --manoeuvre twist both give the road input"),
    (["--manoeuvre", "{tmp}/bad_m.csv"], "{tmp}/bad_m.csv, line 1, column 2: unknown column 'a_z [g]'"),
    (["--manoeuvre", "slalom"], "--manoeuvre: 'slalom' is neither one of none, braking"),
    (["--road", "{tmp}/bad.csv", "--speed", "0"], "speed: "),
])
def test_bad_road_and_manoeuvre_files_exit_2_naming_the_file(args: List[str], message: str, tmp_path: Path,
                                                             capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "bad.csv").write_text("x [m], left [mm], right [mm]\n0, 0, 0\n1, abc, 0\n")
    (tmp_path / "bad_m.csv").write_text("t [s], a_z [g]\n0, 0\n1, 0\n")
    if args[-1] == "0":  # a readable profile: the speed is what is wrong
        (tmp_path / "bad.csv").write_text("x [m], left [mm], right [mm]\n0, 0, 0\n1, 1, 0\n")
    argv = ["run", "truck", *[a.format(tmp=tmp_path) for a in args], "--out", str(tmp_path / "x.rrd")]
    assert cli.main(argv) == 2
    assert message.format(tmp=tmp_path) in capsys.readouterr().err
    assert not (tmp_path / "x.rrd").exists()


def test_a_long_run_shows_its_elapsed_time(capsys: pytest.CaptureFixture[str]) -> None:
    from hydrolink._worker import run_with_activity
    assert run_with_activity(lambda: 42, desc="truck: simulating 60 s", progress=True) == 42
    assert "truck: simulating 60 s: 00:00 elapsed" in capsys.readouterr().err
    assert run_with_activity(lambda: 43, desc="quiet", progress=False) == 43
    assert "quiet" not in capsys.readouterr().err

    def fail() -> None:
        raise hl.SimulationError("CVODE failed at t = 1 s")
    with pytest.raises(hl.SimulationError, match="t = 1 s"):
        run_with_activity(fail, desc="x", progress=True)


def test_the_three_axle_truck_checks_and_runs_at_both_fidelities_from_the_cli(tmp_path: Path,
                                                                              capsys: pytest.CaptureFixture[str]) -> None:
    """hydrolink check, run (both fidelities, a recording and a PNG each) and info on the
    shipped three-axle truck."""
    assert cli.main(["check", "tri-axle"]) == 0
    assert "tri-axle: ok" in capsys.readouterr().out
    for fidelity in ("incompressible", "compressible"):
        rrd = tmp_path / f"tri_{fidelity}.rrd"
        assert cli.main(["run", "tri-axle", "--road", "bump", "--t-end", "1.5", "--dt", "0.005",
                         "--fidelity", fidelity, "--out", str(rrd)]) == 0
        assert rrd.stat().st_size > 10_000 and rrd.with_suffix(".png").stat().st_size > 10_000
    capsys.readouterr()
    assert cli.main(["info", "tri-axle"]) == 0
    out = capsys.readouterr().out
    assert "per axle" in out and all(axle in out for axle in ("front", "middle", "rear"))
    assert all(st in out for st in ("FL", "MR", "RR")) and "undamped modes" in out
