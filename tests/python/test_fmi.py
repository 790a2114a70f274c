"""The FMUs of hl.export_fmu (issue 18) under FMPy as the importer: valid, self-contained,
equal to hl.simulate, parameters as cfg.replace, bad values refused, many instances."""

from __future__ import annotations

import shutil
import subprocess
import zipfile
from pathlib import Path
from typing import Any, Callable

import numpy as np
import pytest

import hydrolink as hl

import fmpy  # noqa: E402  (a test dependency: pyproject extra "test")
from fmpy import extract, read_model_description  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402
from fmpy.fmi2 import FMU2Slave  # noqa: E402
from fmpy.validation import validate_fmu  # noqa: E402

from hydrolink.fmi import export_fmu, library_path  # noqa: E402
from hydrolink.full_vehicle import STATIONS  # noqa: E402

# The runs here compare results or exercise tools; their findings are test_validity's.
pytestmark = pytest.mark.usefixtures("collect_findings")

RUNTIME = {"libc.so.6", "libm.so.6", "libstdc++.so.6", "libgcc_s.so.1", "ld-linux-x86-64.so.2", "linux-vdso.so.1"}


@pytest.fixture(scope="module")
def fmus(tmp_path_factory: pytest.TempPathFactory) -> Callable[..., Path]:
    """export_fmu memoised per (preset, version, kind, fidelity)."""
    folder = tmp_path_factory.mktemp("fmu")
    cache: dict[tuple[str, str, str, str], Path] = {}

    def get(preset: str = "IC-3", version: str = "2.0", kind: str = "co-simulation",
            fidelity: str = "incompressible") -> Path:
        key = (preset, version, kind, fidelity)
        if key not in cache:
            cache[key] = export_fmu(hl.preset(preset), folder / f"{'_'.join(key)}.fmu", fmi_version=version,
                                    kind=kind, fidelity=fidelity, stop_time=2.0)
        return cache[key]
    return get


@pytest.mark.parametrize("version", ["2.0", "3.0"])
@pytest.mark.parametrize("kind", ["co-simulation", "model-exchange"])
@pytest.mark.parametrize("fidelity", ["incompressible", "compressible"])
def test_valid(fmus: Callable[..., Path], version: str, kind: str, fidelity: str) -> None:
    path = fmus("IC-3", version, kind, fidelity)
    assert validate_fmu(str(path)) == []
    names = zipfile.ZipFile(path).namelist()
    platform = "linux64" if version == "2.0" else "x86_64-linux"
    assert f"binaries/{platform}/hydrolink_roll_plane.so" in names
    assert "resources/parameters.txt" in names and "modelDescription.xml" in names


def test_needs_only_the_runtime() -> None:
    """The library needs nothing outside the C/C++ runtime (SUNDIALS is linked in) and
    exports only the FMI functions."""
    lib = library_path()
    needed = [line.split("[")[1].rstrip("]") for line in
              subprocess.run(["readelf", "-d", str(lib)], capture_output=True, text=True, check=True).stdout.splitlines()
              if "(NEEDED)" in line]
    assert needed and set(needed) <= RUNTIME, needed
    ldd = subprocess.run(["ldd", str(lib)], capture_output=True, text=True, check=True).stdout
    resolved = {line.split()[0] for line in ldd.splitlines() if line.strip()}
    assert "not found" not in ldd and {Path(n).name for n in resolved} <= RUNTIME, ldd
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(lib)], capture_output=True, text=True,
                             check=True).stdout.split()[2::3]
    assert symbols and all(s.startswith(("fmi2", "fmi3")) for s in symbols), [s for s in symbols if s[:3] != "fmi"]


class Slave:
    """An FMI 2.0 co-simulation FMU driven step by step through FMPy's FMU2Slave, with
    the inputs' first derivatives over each step (fmpy.simulate_fmu's own
    set_input_derivatives needs exactly nine continuous inputs in FMPy 0.3.32: its
    derivative buffer has a fixed length, so the master loop is written here)."""

    def __init__(self, path: Path, tmp: Path, name: str = "a", tolerance: float = 1e-10,
                 start: dict[str, float] | None = None) -> None:
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(str(path), unzipdir=str(tmp / f"unzip_{name}"))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()
        self.tolerance, self.start = tolerance, start or {}

    def run(self, t: np.ndarray, inputs: Callable[[float], dict[str, float]], outputs: list[str]) -> np.ndarray:
        f = self.fmu
        f.setupExperiment(tolerance=self.tolerance, startTime=float(t[0]))
        for k, v in self.start.items():
            f.setReal([self.vr[k]], [v])
        f.enterInitializationMode()
        f.exitInitializationMode()
        outs = [self.vr[n] for n in outputs]
        rows = [f.getReal(outs)]
        for t0, t1 in zip(t[:-1], t[1:]):
            # The inputs' one-sided limits inside the step: a kink at a communication
            # point (the bump's start and end) belongs to the step it starts.
            a = inputs(float(np.nextafter(t0, np.inf)))
            b = inputs(float(np.nextafter(t1, -np.inf)))
            names = list(a)
            f.setReal([self.vr[n] for n in names], [a[n] for n in names])
            f.setRealInputDerivatives([self.vr[n] for n in names], [1] * len(names),
                                      [(b[n] - a[n]) / (t1 - t0) for n in names])
            f.doStep(float(t0), float(t1 - t0))
            rows.append(f.getReal(outs))
        return np.array(rows)

    def close(self) -> None:
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def _road_inputs(road: Any) -> Callable[[float], dict[str, float]]:
    def at(t: float) -> dict[str, float]:
        x, xd = road(t)
        return {"road.left": x[0], "road.right": x[1], "road_rate.left": xd[0], "road_rate.right": xd[1]}
    return at


CHECKED = [("q.x_s", "q", 0), ("q.theta_s", "q", 1), ("q.theta_u", "q", 3), ("qdd.theta_s", "qdd", 1),
           ("z.left", "z", 0), ("p2.left", "p2", 0), ("p3.right", "p3", 1), ("strut_force.right", "strut_force", 1)]


def _assert_equal(rows: np.ndarray, ref: hl.Result, rel: float) -> None:
    for j, (name, attr, col) in enumerate(CHECKED):
        want = getattr(ref, attr)[:, col]
        peak = np.max(np.abs(want - want[0]))
        err = np.max(np.abs(rows[:, j] - want))
        assert err <= rel * peak, f"{name}: max |FMU - hl.simulate| = {err:.3g}, peak {peak:.3g}"


def test_co_simulation_equals_simulate_bump(fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Out-of-phase bump, communication step 1 ms: every communication point equals
    hl.simulate to 1e-6 of the peak (measured: 2e-8)."""
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    ref = hl.simulate(cfg, road=road, t_end=2.0, dt=1e-3, rtol=1e-10, atol=1e-12)
    slave = Slave(fmus("IC-3"), tmp_path)
    rows = slave.run(ref.t, _road_inputs(road), [n for n, _, _ in CHECKED] + ["tyre_force.left"])
    slave.close()
    _assert_equal(rows[:, :-1], ref, 1e-6)
    # The tyre force jumps with the road's rate at the bump's ends: compare off them.
    off = ~np.isin(np.round(ref.t, 9), [0.1, 0.3])
    want = ref.tyre_force[:, 0]
    assert np.max(np.abs(rows[off, -1] - want[off])) <= 1e-6 * np.max(np.abs(want))


def test_co_simulation_compressible(fmus: Callable[..., Path], tmp_path: Path) -> None:
    """The compressible fidelity's FMU (BDF, restarted at every 1 ms step) on the bump:
    within 1e-5 of the peak of hl.simulate's continuous run (measured: at most 3.6e-6, in
    the strut force; the stiff pressures carry the restarts' differences)."""
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    ref = hl.simulate(cfg, road=road, t_end=0.6, dt=1e-3, rtol=1e-10, atol=1e-12, fidelity="compressible")
    slave = Slave(fmus("IC-3", "2.0", "co-simulation", "compressible"), tmp_path)
    rows = slave.run(ref.t, _road_inputs(road), [n for n, _, _ in CHECKED])
    slave.close()
    _assert_equal(rows, ref, 1e-5)


def test_co_simulation_equals_simulate_lane_change(fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Lane change (0.3 g, 0.25 Hz: kinks at 0 and 4 s on the grid), a_y interpolated
    linearly over each 1 ms step from its derivative."""
    cfg = hl.preset("IC-2")
    lateral = hl.excitation.lane_change(0.3 * hl.G, 0.25, 1.0, 0.0)
    ref = hl.simulate(cfg, lateral=lateral, t_end=5.0, dt=1e-3, rtol=1e-10, atol=1e-12)
    slave = Slave(fmus("IC-2"), tmp_path)
    rows = slave.run(ref.t, lambda t: {"lateral": lateral(t)}, [n for n, _, _ in CHECKED])
    slave.close()
    _assert_equal(rows, ref, 1e-6)


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_model_exchange_under_fmpy_cvode(fmus: Callable[..., Path], version: str) -> None:
    """FMPy's own CVode on the model-exchange FMU from a set start state (a free
    vibration: FMPy's CVode holds inputs and steps past communication points, so a
    road-driven run would measure that instead), rtol 1e-8: agrees with hl.simulate."""
    cfg = hl.preset("IC-3")
    ref = hl.simulate(cfg, t_end=2.0, dt=1e-3, q0=[0.02, 0.01, 0.0, 0.0], qd0=[0.0, 0.1, 0.0, 0.0])
    res = fmpy.simulate_fmu(str(fmus("IC-3", version, "model-exchange")), stop_time=2.0, output_interval=1e-3,
                            relative_tolerance=1e-8, start_values={"y[0]": 0.02, "y[1]": 0.01, "y[5]": 0.1},
                            output=[n for n, _, _ in CHECKED])
    assert np.allclose(res["time"], ref.t)
    _assert_equal(np.column_stack([res[n] for n, _, _ in CHECKED]), ref, 1e-5)


def test_parameters_act_as_replace(fmus: Callable[..., Path]) -> None:
    """A parameter set through the FMU changes the run as cfg.replace does."""
    cfg = hl.preset("IC-3")
    kw = dict(t_end=1.0, dt=1e-3, q0=[0.0, 0.02, 0.0, 0.0])
    base = hl.simulate(cfg, **kw)  # type: ignore[arg-type]
    new = hl.simulate(cfg.replace(sprung_mass=16000.0, orifice_area=(2e-4, 2e-4)), **kw)  # type: ignore[arg-type]
    res = fmpy.simulate_fmu(str(fmus("IC-3", "3.0", "model-exchange")), stop_time=1.0, output_interval=1e-3,
                            relative_tolerance=1e-9,
                            start_values={"y[1]": 0.02, "vehicle.sprung_mass": 16000.0,
                                          "struts[left].orifice_area": 2e-4, "struts[right].orifice_area": 2e-4},
                            output=["q.theta_s", "q.x_s"])
    peak = np.max(np.abs(new.q[:, 1]))
    assert np.max(np.abs(res["q.theta_s"] - new.q[:, 1])) <= 1e-5 * peak
    assert np.max(np.abs(new.q[:, 1] - base.q[:, 1])) > 0.05 * peak  # the change is visible


def test_bad_parameter_is_an_error_naming_it(fmus: Callable[..., Path], tmp_path: Path,
                                             capsys: pytest.CaptureFixture[str]) -> None:
    slave = Slave(fmus("IC-3"), tmp_path)
    f, vr = slave.fmu, slave.vr
    with pytest.raises(FMICallException):
        f.setReal([vr["vehicle.sprung_mass"]], [-1.0])
    assert "sprung_mass" in capsys.readouterr().out
    with pytest.raises(FMICallException):
        f.setReal([vr["struts[left].static_pressure"]], [float("nan")])
    assert "struts[left].static_pressure" in capsys.readouterr().out
    with pytest.raises(FMICallException):
        f.setReal([99999], [1.0])
    assert "99999" in capsys.readouterr().out
    # The refused values left the design as it was: the instance still initialises and runs.
    t = np.linspace(0.0, 0.05, 51)
    rows = slave.run(t, lambda _t: {"lateral": 2.0}, ["q.theta_s"])
    assert np.all(np.isfinite(rows)) and abs(rows[-1, 0]) > 0
    with pytest.raises(FMICallException):  # fixed after initialization
        f.setReal([vr["vehicle.sprung_mass"]], [15000.0])
    assert "fixed parameter" in capsys.readouterr().out
    slave.close()


def test_many_instances_reset_and_rerun(fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Eight instances of one FMU in one process, each run, reset and run again: the same
    result (and valgrind on the same calls in `make valgrind`)."""
    road = hl.excitation.half_sine(0.05, 0.2, 0.0, "out-of-phase")
    t = np.linspace(0.0, 0.3, 301)
    slaves = [Slave(fmus("IC-3"), tmp_path, name=f"i{k}", start={"vehicle.sprung_mass": 14000.0 + 100 * k})
              for k in range(8)]
    first = [s.run(t, _road_inputs(road), ["q.theta_s"]) for s in slaves]
    for s in slaves:
        s.fmu.reset()
    again = [s.run(t, _road_inputs(road), ["q.theta_s"]) for s in slaves]
    for a, b in zip(first, again):
        assert np.array_equal(a, b)
    assert not np.array_equal(first[0], first[-1])  # the instances' parameters differ
    for s in slaves:
        s.close()


def test_export_refuses_bad_arguments(tmp_path: Path) -> None:
    cfg = hl.preset("IC-3")
    for kw, name in ((dict(fmi_version="1.0"), "fmi_version"), (dict(kind="scheduled"), "kind"),
                     (dict(fidelity="exact"), "fidelity"), (dict(step_size=0.0), "step_size")):
        with pytest.raises(ValueError, match=name):
            export_fmu(cfg, tmp_path / "x.fmu", **kw)  # type: ignore[arg-type]
    with pytest.raises(ValueError, match="model"):
        export_fmu("IC-3", tmp_path / "x.fmu")  # type: ignore[arg-type]
    assert not list(tmp_path.iterdir())  # nothing half-written


def test_cli_export_fmu(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """``hydrolink export-fmu VEHICLE``: a shipped vehicle's FMU, valid; a full vehicle's
    (the truck) too; a missing vehicle is bad input (exit 2), nothing written."""
    from hydrolink import cli

    out = tmp_path / "ic3.fmu"
    assert cli.main(["export-fmu", "IC-3", "--fmi-version", "2.0", "--kind", "model-exchange", "--out", str(out)]) == 0
    assert "wrote" in capsys.readouterr().out
    assert validate_fmu(str(out)) == []
    assert read_model_description(str(out)).modelExchange is not None
    assert cli.main(["export-fmu", "truck", "--out", str(tmp_path / "truck.fmu")]) == 0
    assert "wrote" in capsys.readouterr().out
    names = {v.name for v in read_model_description(str(tmp_path / "truck.fmu")).modelVariables}
    assert {"road.RR", "longitudinal", "q.phi", "circuits[0].gas_volume"} <= names
    assert cli.main(["export-fmu", "no_such_vehicle.toml", "--out", str(tmp_path / "x.fmu")]) == 2
    assert capsys.readouterr().err
    assert not (tmp_path / "x.fmu").exists()


# The full vehicle (hl.FullVehicle): the thesis bus on two axles, X-coupled.
BUS_SPEED = 20.0  # m/s: the rear wheels meet the front's road wheelbase / speed = 0.3 s later


@pytest.fixture(scope="module")
def bus_fmus(tmp_path_factory: pytest.TempPathFactory) -> Callable[..., Path]:
    """export_fmu of the IC-3 bus with layout "x", memoised per (version, kind, fidelity)."""
    folder = tmp_path_factory.mktemp("bus_fmu")
    bus = hl.FullVehicle(hl.preset("IC-3"), layout="x")
    cache: dict[tuple[str, str, str], Path] = {}

    def get(version: str = "2.0", kind: str = "co-simulation", fidelity: str = "incompressible") -> Path:
        key = (version, kind, fidelity)
        if key not in cache:
            cache[key] = export_fmu(bus, folder / f"bus_{'_'.join(key)}.fmu", fmi_version=version, kind=kind,
                                    fidelity=fidelity, stop_time=1.0)
        return cache[key]
    return get


# Every version, kind and fidelity among these three and the truck's below (FMI 2.0 model
# exchange): FMPy's validation takes 3 s each for the full vehicle's 270 variables.
@pytest.mark.parametrize(("version", "kind", "fidelity"), [("2.0", "co-simulation", "incompressible"),
                                                           ("3.0", "model-exchange", "compressible"),
                                                           ("3.0", "co-simulation", "compressible")])
def test_full_vehicle_valid(bus_fmus: Callable[..., Path], version: str, kind: str, fidelity: str) -> None:
    path = bus_fmus(version, kind, fidelity)
    assert validate_fmu(str(path)) == []
    platform = "linux64" if version == "2.0" else "x86_64-linux"
    assert f"binaries/{platform}/hydrolink_full_vehicle.so" in zipfile.ZipFile(path).namelist()
    names = {v.name for v in read_model_description(str(path)).modelVariables}
    for s in STATIONS:
        assert {f"road.{s}", f"road_rate.{s}", f"z.{s}", f"p2.{s}", f"strut_force.{s}", f"tyre_force.{s}",
                f"damper_stage.{s}", f"vehicle.struts[{s}].orifice_area"} <= names
    assert {"lateral", "longitudinal", "q.z_b", "q.phi", "q.theta", "qdd.theta_r", "vehicle.axles[rear].mass",
            "vehicle.body_mass"} <= names


def _wheel_inputs(road: Any, delay: float) -> Callable[[float], dict[str, float]]:
    """The front wheels on ``road``, the rear ones on it ``delay`` later (simulate_full's speed)."""
    def at(t: float) -> dict[str, float]:
        out = {}
        for axle, tt in (("F", t), ("R", t - delay)):
            x, xd = road(tt) if tt >= 0 else ((0.0, 0.0), (0.0, 0.0))
            for i, side in enumerate("LR"):
                out[f"road.{axle}{side}"], out[f"road_rate.{axle}{side}"] = x[i], xd[i]
        return out
    return at


FULL_CHECKED = [("q.z_b", "q", 0), ("q.phi", "q", 1), ("q.theta", "q", 2), ("q.theta_f", "q", 4),
                ("qdd.phi", "qdd", 1), ("z.FL", "z", 0), ("z.RR", "z", 3), ("p2.FR", "p2", 1), ("p3.RL", "p3", 2),
                ("strut_force.RR", "strut_force", 3)]


def _assert_full_equal(rows: np.ndarray, ref: hl.FullResult, rel: float) -> None:
    for j, (name, attr, col) in enumerate(FULL_CHECKED):
        want = getattr(ref, attr)[:, col]
        peak = np.max(np.abs(want - want[0]))
        err = np.max(np.abs(rows[:, j] - want))
        assert err <= rel * peak, f"{name}: max |FMU - hl.simulate_full| = {err:.3g}, peak {peak:.3g}"


def test_full_vehicle_co_simulation_equals_simulate_full(bus_fmus: Callable[..., Path], tmp_path: Path) -> None:
    """An out-of-phase bump under the front wheels, the rear ones 0.3 s later (20 m/s on a
    6 m wheelbase), communication step 1 ms: every communication point equals
    hl.simulate_full to 1e-6 of the peak; the stage and tyre forces too (off the bump's ends)."""
    bus = hl.FullVehicle(hl.preset("IC-3"), layout="x")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    ref = hl.simulate_full(bus, road=road, speed=BUS_SPEED, t_end=1.0, dt=1e-3, rtol=1e-10, atol=1e-12)
    slave = Slave(bus_fmus(), tmp_path)
    rows = slave.run(ref.t, _wheel_inputs(road, bus.wheelbase / BUS_SPEED),
                     [n for n, _, _ in FULL_CHECKED] + ["tyre_force.FL", "tyre_force.RR"])
    stage = np.array(slave.fmu.getInteger([slave.vr[f"damper_stage.{s}"] for s in STATIONS]))
    slave.close()
    _assert_full_equal(rows[:, :-2], ref, 1e-6)
    off = ~np.isin(np.round(ref.t, 9), [0.1, 0.3, 0.4, 0.6])  # the tyre force jumps with the road's rate there
    for j, col in ((-2, 0), (-1, 3)):
        want = ref.tyre_force[:, col]
        assert np.max(np.abs(rows[off, j] - want[off])) <= 1e-6 * np.max(np.abs(want))
    assert np.array_equal(stage, ref.damper_stage[-1])
    assert np.max(np.abs(ref.q[:, 1])) > 1e-4  # the delayed rear bump pitches the body


def test_full_vehicle_parameters_act_as_replace(bus_fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Body mass and the four orifices set through the FMU, under braking (a_x) and a
    lane change: the run of FullVehicle.replace / config.replace, to 1e-6 of the peak. The
    FMU's parameters are the C++ design's: its pitch inertia stays the exported one, where
    FullVehicle derives it from the body mass unless given."""
    bus = hl.FullVehicle(hl.preset("IC-3"), layout="x")
    new = hl.FullVehicle(hl.preset("IC-3").replace(orifice_area=(2e-4, 2e-4)), layout="x").replace(
        body_mass=16000.0, pitch_inertia=bus.to_design().vehicle.pitch_inertia)
    # Slow (0.1 Hz) so that the inputs' linear interpolation over a 1 ms step (the master's
    # input derivatives) stays well below 1e-6 of the response: at 0.25 Hz it reaches 1.7e-6
    # in the pitch acceleration, which a_x drives directly.
    # slow on purpose (see the comment above): 47 m sideways, beyond a lane change's usual range
    with pytest.warns(hl.ModelValidityWarning, match="lateral offset"):
        lateral = hl.excitation.lane_change(0.3 * hl.G, 0.1, 1.0, 0.0)
    with pytest.warns(hl.ModelValidityWarning, match="lateral offset"):
        longitudinal = hl.excitation.lane_change(-0.3 * hl.G, 0.1, 0.5, 0.0)
    kw: dict[str, Any] = dict(lateral=lateral, longitudinal=longitudinal, t_end=0.8, dt=1e-3, rtol=1e-10, atol=1e-12)
    base, want = hl.simulate_full(bus, **kw), hl.simulate_full(new, **kw)
    start = {"vehicle.body_mass": 16000.0} | {f"vehicle.struts[{s}].orifice_area": 2e-4 for s in STATIONS}
    slave = Slave(bus_fmus(), tmp_path, start=start)
    rows = slave.run(want.t, lambda t: {"lateral": lateral(t), "longitudinal": longitudinal(t)},
                     [n for n, _, _ in FULL_CHECKED])
    slave.close()
    _assert_full_equal(rows, want, 1e-6)
    peak = np.max(np.abs(want.q[:, 1]))
    assert np.max(np.abs(want.q[:, 1] - base.q[:, 1])) > 0.05 * peak  # the change is visible in the pitch


def test_full_vehicle_custom_circuits(tmp_path: Path) -> None:
    """A vehicle file's own netlist (the truck: per-axle hardware, layout "custom") through
    the parameter file: FMPy's CVode on the model-exchange FMU from a set start state
    agrees with hl.simulate_full."""
    truck = hl.load_vehicle("truck")
    assert isinstance(truck, hl.FullVehicle) and truck.hydraulic_layout == "custom"
    path = export_fmu(truck, tmp_path / "truck.fmu", fmi_version="2.0", kind="model-exchange")
    assert validate_fmu(str(path)) == []
    y0 = np.zeros(truck.model.state_size(hl._core.Fidelity.incompressible))
    y0[0], y0[8] = 0.02, 0.1  # body bounce 2 cm, pitch rate 0.1 rad/s
    ref = hl.simulate_full(truck, t_end=0.5, dt=1e-3, y0=y0)
    res = fmpy.simulate_fmu(str(path), stop_time=0.5, output_interval=1e-3, relative_tolerance=1e-8,
                            start_values={"y[0]": 0.02, "y[8]": 0.1}, output=[n for n, _, _ in FULL_CHECKED])
    assert np.allclose(res["time"], ref.t)
    _assert_full_equal(np.column_stack([res[n] for n, _, _ in FULL_CHECKED]), ref, 1e-5)


def test_full_vehicle_bad_values_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """A bad per-axle value through the FMU is an error naming it; a parameter file whose
    netlist size is out of range or that lacks a key gives no instance, the log naming the key."""
    truck = hl.load_vehicle("truck")
    assert isinstance(truck, hl.FullVehicle)
    path = export_fmu(truck, tmp_path / "truck.fmu", fmi_version="2.0")
    slave = Slave(path, tmp_path)
    with pytest.raises(FMICallException):
        slave.fmu.setReal([slave.vr["vehicle.axles[rear].mass"]], [-5.0])
    assert "vehicle.axles[rear].mass = -5 refused" in capsys.readouterr().out
    slave.close()
    md = read_model_description(str(path))
    for old, new, key in (("circuits[0].nodes.size = 2", "circuits[0].nodes.size = 65", "circuits[0].nodes.size"),
                          ("vehicle.struts[RL].head_area = ", "# ", "vehicle.struts[RL].head_area")):
        folder = Path(extract(str(path), unzipdir=str(tmp_path / "bad")))
        text = (folder / "resources" / "parameters.txt").read_text()
        assert old in text
        (folder / "resources" / "parameters.txt").write_text(text.replace(old, new))
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(folder), modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName="bad")
        with pytest.raises(Exception, match="instantiate"):
            fmu.instantiate()
        assert key in capsys.readouterr().out
        shutil.rmtree(folder)
