"""The `hydrolink` command (python/hydrolink/cli.py): each subcommand on a shipped vehicle
and a file, help texts, and the exit codes 0 ok, 2 bad input, 1 failed run."""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

import hydrolink as hl
from hydrolink import cli
from hydrolink import vehicle_file as vf

# The runs here compare results or exercise tools; their findings are test_validity's.
pytestmark = pytest.mark.usefixtures("collect_findings")

ROOT = Path(__file__).resolve().parents[2]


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

    def fail(*args: object, **kwargs: object) -> None:
        e = hl.SimulationError("CVODE failed at t = 0.1 s")
        e.t, e.flag, e.state = 0.1, "CV_TOO_MUCH_WORK", []
        raise e
    monkeypatch.setattr(cli, "simulate_full", fail)
    assert cli.main(["run", "truck", "--road", "bump", "--out", str(tmp_path / "x.rrd")]) == 1
    assert "the run failed" in capsys.readouterr().err
    assert not (tmp_path / "x.rrd").exists()


def test_sweep(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    png = tmp_path / "sweep.png"
    assert cli.main(["sweep", "IC-3", "--mode", "roll", "--linear", "--points", "6", "--out", str(png)]) == 0
    assert "sprung T_roll" in capsys.readouterr().out and png.stat().st_size > 10_000
    assert cli.main(["sweep", "truck"]) == 2
    assert "roll-plane" in capsys.readouterr().err
