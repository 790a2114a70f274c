"""The FMUs of hl.export_fmu (issue 18) under FMPy as the importer: valid, self-contained,
equal to hl.simulate, parameters as cfg.replace, bad values refused, many instances."""

from __future__ import annotations

import ctypes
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
                 start: dict[str, float] | None = None, logging: bool = False) -> None:
        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.dir = extract(str(path), unzipdir=str(tmp / f"unzip_{name}"))
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(loggingOn=logging)
        self.tolerance, self.start = tolerance, start or {}
        self.initialized = False  # fmi2Terminate is allowed only after initialization (FMI 2.0 4.2.4)

    def run(self, t: np.ndarray, inputs: Callable[[float], dict[str, float]], outputs: list[str]) -> np.ndarray:
        """Initialise at t[0] and step to t[-1]: the outputs at every t."""
        f = self.fmu
        f.setupExperiment(tolerance=self.tolerance, startTime=float(t[0]))
        for k, v in self.start.items():
            f.setReal([self.vr[k]], [v])
        f.enterInitializationMode()
        f.exitInitializationMode()
        self.initialized = True
        return np.vstack([f.getReal([self.vr[n] for n in outputs]), self.steps(t, inputs, outputs)])

    def steps(self, t: np.ndarray, inputs: Callable[[float], dict[str, float]], outputs: list[str]) -> np.ndarray:
        """Step an initialised instance from t[0] to t[-1]: the outputs at t[1:]."""
        f = self.fmu
        outs = [self.vr[n] for n in outputs]
        rows = []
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
        if self.initialized:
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


def test_co_simulation_with_a_measured_table_damper(tmp_path: Path) -> None:
    """A strut with hl.TableDamper: the FMU reads the curve from its parameter file and
    its co-simulation equals hl.simulate like the orifice's (1e-6 of the peak)."""
    v = (-1.5, -0.5, -0.1, 0.0, 0.1, 0.5, 1.5)
    cfg = hl.preset("IC-3").replace(damper=(hl.TableDamper(velocity=v, force=(-30e3, -12e3, -3e3, 0.0, 4e3, 15e3, 40e3)),
                                            "fixed"))
    path = hl.export_fmu(cfg, tmp_path / "table.fmu", fmi_version="2.0", kind="co-simulation")
    assert "dampers[left].table.velocity = -1.5,-0.5" in (
        zipfile.ZipFile(path).read("resources/parameters.txt").decode())
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    ref = hl.simulate(cfg, road=road, t_end=1.0, dt=1e-3, rtol=1e-10, atol=1e-12)
    slave = Slave(path, tmp_path)
    rows = slave.run(ref.t, _road_inputs(road), [n for n, _, _ in CHECKED])
    slave.close()
    _assert_equal(rows, ref, 1e-6)
    plain = hl.simulate(hl.preset("IC-3"), road=road, t_end=1.0, dt=1e-3)
    assert np.max(np.abs(plain.q[:, 1] - ref.q[:, 1])) > 1e-3 * np.max(np.abs(ref.q[:, 1]))  # the table acts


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
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")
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
    """The front wheels on ``road``, the rear ones on it ``delay`` later (simulate's speed)."""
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
        assert err <= rel * peak, f"{name}: max |FMU - hl.simulate| = {err:.3g}, peak {peak:.3g}"


def test_full_vehicle_co_simulation_equals_simulate(bus_fmus: Callable[..., Path], tmp_path: Path) -> None:
    """An out-of-phase bump under the front wheels, the rear ones 0.3 s later (20 m/s on a
    6 m wheelbase), communication step 1 ms: every communication point equals
    hl.simulate to 1e-6 of the peak; the stage and tyre forces too (off the bump's ends)."""
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    ref = hl.simulate(bus, road=road, speed=BUS_SPEED, t_end=1.0, dt=1e-3, rtol=1e-10, atol=1e-12)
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


def test_three_axle_co_simulation_equals_simulate(tmp_path: Path) -> None:
    """The shipped three-axle truck: its FMU (FMI 2.0 co-simulation) validates, names its six
    stations and nine coordinates, and under a left bump that each axle meets after its
    distance over 10 m/s equals hl.simulate at every communication point to 1e-6 of
    the peak."""
    truck = hl.load_vehicle("tri-axle")
    assert isinstance(truck, hl.FullVehicle)
    path = export_fmu(truck, tmp_path / "tri.fmu", fmi_version="2.0")
    assert validate_fmu(str(path)) == []
    names = {v.name for v in read_model_description(str(path)).modelVariables}
    assert {"road.ML", "road_rate.RR", "p2.MR", "q.theta_3", "vehicle.axle_distance[middle]",
            "vehicle.axles[middle].mass", "vehicle.struts[RL].head_area", "longitudinal"} <= names
    speed = 10.0
    road = hl.excitation.half_sine(0.03, 0.2, 0.05, "left")  # long enough for the master's linear inputs
    with hl.validity.collecting():
        ref = hl.simulate(truck, road=road, speed=speed, t_end=1.0, dt=1e-3, rtol=1e-10, atol=1e-12)

    def at(t: float) -> dict[str, float]:
        out = {}
        for axle, dist in zip("FMR", truck.axle_distances()):
            tt = t - dist / speed
            x, xd = road(tt) if tt >= 0 else ((0.0, 0.0), (0.0, 0.0))
            for i, side in enumerate("LR"):
                out[f"road.{axle}{side}"], out[f"road_rate.{axle}{side}"] = x[i], xd[i]
        return out

    checked = [("q.z_b", "q", 0), ("q.phi", "q", 1), ("q.theta", "q", 2), ("q.theta_2", "q", 6),
               ("z.ML", "z", 2), ("z.RR", "z", 5), ("p2.ML", "p2", 2), ("p3.RL", "p3", 4)]
    slave = Slave(path, tmp_path)
    rows = slave.run(ref.t, at, [n for n, _, _ in checked])
    slave.close()
    for j, (name, attr, col) in enumerate(checked):
        want = getattr(ref, attr)[:, col]
        peak = np.max(np.abs(want - want[0]))
        assert peak > 0 and np.max(np.abs(rows[:, j] - want)) <= 1e-6 * peak, name


def test_full_vehicle_parameters_act_as_replace(bus_fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Body mass and the four orifices set through the FMU, under braking (a_x) and a
    lane change: the run of FullVehicle.replace / config.replace, to 1e-6 of the peak. The
    FMU's parameters are the C++ design's: its pitch inertia stays the exported one, where
    FullVehicle derives it from the body mass unless given."""
    bus = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="x")
    new = hl.FullVehicle.from_roll_plane(hl.preset("IC-3").replace(orifice_area=(2e-4, 2e-4)), layout="x").replace(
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
    base, want = hl.simulate(bus, **kw), hl.simulate(new, **kw)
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
    agrees with hl.simulate."""
    truck = hl.load_vehicle("truck")
    assert isinstance(truck, hl.FullVehicle) and truck.hydraulic_layout == "custom"
    path = export_fmu(truck, tmp_path / "truck.fmu", fmi_version="2.0", kind="model-exchange")
    assert validate_fmu(str(path)) == []
    y0 = np.zeros(truck.model.state_size(hl._core.Fidelity.incompressible))
    y0[0], y0[8] = 0.02, 0.1  # body bounce 2 cm, pitch rate 0.1 rad/s
    ref = hl.simulate(truck, t_end=0.5, dt=1e-3, y0=y0)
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


# Tunable parameters, FMU state, event indicators, directional derivatives (docs/fmi.md).

def test_tunable_parameter_mid_run_equals_chained_runs(fmus: Callable[..., Path], tmp_path: Path,
                                                      capsys: pytest.CaptureFixture[str]) -> None:
    """Co-simulation: after a 0.2 s out-of-phase bump, the orifice areas set to 2e-4 m^2 at
    t = 0.25 s (between doStep calls) continue the run as hl.simulate of
    cfg.replace(orifice_area=...) from the state reached does (measured: 2e-9 of the
    peak); a bad tunable value is an error naming it, value and range, and the run goes on
    with the old one."""
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.0, "out-of-phase")
    first = hl.simulate(cfg, road=road, t_end=0.25, dt=1e-3, rtol=1e-10, atol=1e-12)
    changed = cfg.replace(orifice_area=(2e-4, 2e-4))
    second = hl.simulate(changed, t_end=0.25, dt=1e-3, rtol=1e-10, atol=1e-12, q0=first.q[-1], qd0=first.qd[-1])
    unchanged = hl.simulate(cfg, t_end=0.25, dt=1e-3, rtol=1e-10, atol=1e-12, q0=first.q[-1], qd0=first.qd[-1])
    md = read_model_description(str(fmus("IC-3")))
    tunable = {v.name for v in md.modelVariables if v.variability == "tunable"}
    assert {"struts[left].orifice_area", "dampers[left].multistage.crack_pressure", "vehicle.tyre_damping[left]",
            "struts[left].stop_damping"} <= tunable
    assert not {"vehicle.sprung_mass", "struts[left].static_pressure", "struts[left].gas_volume"} & tunable
    slave = Slave(fmus("IC-3"), tmp_path, tolerance=1e-10)
    f, vr = slave.fmu, slave.vr
    rows1 = slave.run(first.t, _road_inputs(road), ["q.theta_s"])
    with pytest.raises(FMICallException):
        f.setReal([vr["struts[left].orifice_area"]], [-1e-4])
    out = capsys.readouterr().out
    assert "struts[left].orifice_area" in out and "-0.0001" in out and "> 0" in out, out
    f.setReal([vr["struts[left].orifice_area"], vr["struts[right].orifice_area"]], [2e-4, 2e-4])
    rows2 = slave.steps(first.t[-1] + second.t, _road_inputs(road), ["q.theta_s"])
    slave.close()
    peak = np.max(np.abs(first.q[:, 1]))
    assert np.max(np.abs(rows1[:, 0] - first.q[:, 1])) <= 1e-6 * peak
    assert np.max(np.abs(rows2[:, 0] - second.q[1:, 1])) <= 1e-6 * peak
    assert np.max(np.abs(unchanged.q[:, 1] - second.q[:, 1])) > 0.05 * peak  # the change is visible


def test_tunable_model_exchange_in_event_mode_only(fmus: Callable[..., Path], tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """Model exchange: a tunable parameter is set in event mode (the derivatives change at
    once, the state stays); in continuous-time mode it is refused, naming the rule."""
    from fmpy.fmi2 import FMU2Model

    path = fmus("IC-3", "2.0", "model-exchange")
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU2Model(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path / "me")),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me")
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.setReal([vr["y[1]"], vr["y[5]"]], [0.02, 0.1])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    n = sum(v.name.startswith("y[") for v in md.modelVariables)
    x0, d0 = np.zeros(n), np.zeros(n)
    fmu.getContinuousStates(_ptr(x0), n)
    fmu.getDerivatives(_ptr(d0), n)
    fmu.setReal([vr["struts[left].orifice_area"]], [2e-4])  # still in event mode after initialization
    fmu.enterContinuousTimeMode()
    x1, d1 = np.zeros(n), np.zeros(n)
    fmu.getContinuousStates(_ptr(x1), n)
    fmu.getDerivatives(_ptr(d1), n)
    assert np.array_equal(x0, x1) and not np.array_equal(d0, d1)
    with pytest.raises(FMICallException):
        fmu.setReal([vr["struts[right].orifice_area"]], [2e-4])
    assert "event mode" in capsys.readouterr().out
    fmu.terminate()
    fmu.freeInstance()


def test_fmu_state_restores_bit_for_bit(fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Co-simulation (FMI 2.0): save the state, run on (a tunable changed), restore it, or
    its serialised bytes deserialised, and run on again: the same numbers bit for bit."""
    road = hl.excitation.half_sine(0.05, 0.2, 0.02, "out-of-phase")
    t = np.linspace(0.0, 0.1, 101)
    names = ["q.theta_s", "p2.left", "strut_force.right", "tyre_force.left"]
    slave = Slave(fmus("IC-3"), tmp_path)
    f = slave.fmu
    slave.run(t[:51], _road_inputs(road), names)
    state = f.getFMUstate()
    serialized = f.serializeFMUstate(state)
    after = slave.steps(t[50:], _road_inputs(road), names)
    f.setReal([slave.vr["struts[left].orifice_area"]], [1e-4])  # part of the state too
    f.setFMUstate(state)
    again = slave.steps(t[50:], _road_inputs(road), names)
    f.setFMUstate(f.deSerializeFMUstate(serialized))
    from_bytes = slave.steps(t[50:], _road_inputs(road), names)
    f.freeFMUstate(state)
    slave.close()
    assert np.array_equal(after, again) and np.array_equal(after, from_bytes)
    assert np.ptp(after[:, 0]) > 0


def _ptr(a: np.ndarray) -> Any:
    """A float64 array as the double* FMPy's low-level calls take."""
    return np.ascontiguousarray(a, dtype=float).ctypes.data_as(ctypes.POINTER(ctypes.c_double))


def _me3(path: Path, tmp: Path, start: dict[str, float]) -> tuple[Any, dict[str, int], int]:
    """An initialised FMI 3.0 model-exchange instance, its value references, its state count."""
    from fmpy.fmi3 import FMU3Model

    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    fmu = FMU3Model(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp / "me3")),
                    modelIdentifier=md.modelExchange.modelIdentifier, instanceName="me3")
    fmu.instantiate()
    fmu.setFloat64([vr[k] for k in start], list(start.values()))
    fmu.enterInitializationMode(startTime=0.0)
    fmu.exitInitializationMode()
    return fmu, vr, sum(v.name.startswith("y[") for v in md.modelVariables)


def test_fmu_state_model_exchange(fmus: Callable[..., Path], tmp_path: Path) -> None:
    """Model exchange (FMI 3.0): the state saved, the instance moved (time, states, a
    tunable parameter), the state restored (directly or from its bytes): the derivatives
    and outputs at the saved point bit for bit."""
    fmu, vr, n = _me3(fmus("IC-3", "3.0", "model-exchange", "compressible"), tmp_path, {"y[1]": 0.02})
    ders, outs = [vr[f"der(y[{i}])"] for i in range(n)], [vr["q.theta_s"], vr["p2.left"], vr["qdd.theta_s"]]
    fmu.setTime(0.1)
    before = fmu.getFloat64(ders + outs)
    state = fmu.getFMUState()
    data = fmu.serializeFMUState(state)
    fmu.setFloat64([vr["dampers[left].multistage.tuning"]], [2.0])  # still in event mode
    fmu.enterContinuousTimeMode()
    fmu.setTime(0.3)
    fmu.setContinuousStates(_ptr(np.full(n, 0.01)), n)
    moved = fmu.getFloat64(ders + outs)
    fmu.setFMUState(state)
    assert fmu.getFloat64(ders + outs) == before != moved
    fmu.setFMUState(fmu.deserializeFMUState(data))
    assert fmu.getFloat64(ders + outs) == before
    fmu.freeFMUState(state)
    fmu.terminate()
    fmu.freeInstance()


def _crossings(t: np.ndarray, flags: np.ndarray) -> np.ndarray:
    """The sample intervals (t_k-1, t_k] in which any column of ``flags`` changes: t_k."""
    k = np.nonzero(np.any(np.diff(flags.astype(int), axis=0) != 0, axis=1))[0] + 1
    return t[k]


def _events(res: Any) -> np.ndarray:
    """FMPy records an event's time twice (before and after it)."""
    t = res["time"]
    return t[1:][np.diff(t) == 0]


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_event_indicators_where_the_model_switches(tmp_path: Path, version: str) -> None:
    """Model exchange under FMPy's CVode: the events (zero crossings of the indicators) fall
    in the 0.1 ms sample where hl.simulate's in_contact, damper_stage or stop_force != 0
    change, and every such change has its event: lift-off and touch-down of the
    unconnected roll plane dropped 5 cm (axle), the multistage damper's stages and the
    rebound stop of a variant with short travels."""
    liftoff = hl.preset("unconnected")
    staged = liftoff.replace(damper=hl.MultiStageDamper(crack_pressure=5e5, open_pressure=8e5),
                             bump_travel=(0.04, 0.04), rebound_travel=(0.04, 0.04))
    for cfg, t_end, flags in ((liftoff, 0.3, lambda r: r.in_contact),
                              (staged, 0.06, lambda r: np.hstack([r.damper_stage, r.stop_force != 0]))):
        ref = hl.simulate(cfg, t_end=t_end, dt=1e-4, q0=[0.0, 0.0, -0.05, 0.0])
        want = _crossings(ref.t, flags(ref))
        path = export_fmu(cfg, tmp_path / f"{cfg.name}{version}.fmu", fmi_version=version, kind="model-exchange")
        assert read_model_description(str(path)).numberOfEventIndicators == 8
        res = fmpy.simulate_fmu(str(path), stop_time=t_end, output_interval=1e-3, relative_tolerance=1e-8,
                                start_values={"y[2]": -0.05}, output=["in_contact.left", "damper_stage.left"])
        got = _events(res)
        assert len(want) >= 2 and len(got) == len(want), (got, want)
        assert np.all((got > want - 1e-4 - 1e-9) & (got <= want + 1e-9)), (got, want)
        if cfg is liftoff:  # the Boolean output: off the ground between the two events only
            t, lifted = res["time"], (res["time"] > got[0]) & (res["time"] < got[1])
            assert lifted.any() and not res["in_contact.left"][lifted].any()
            assert res["in_contact.left"][(t < got[0]) | (t > got[1])].all()


@pytest.mark.parametrize("fidelity", ["incompressible", "compressible"])
def test_directional_derivatives_match_differences(fmus: Callable[..., Path], tmp_path: Path,
                                                   fidelity: str) -> None:
    """d der(y) / d y_j through fmi3GetDirectionalDerivative (the core's analytic Jacobian)
    against central differences of the derivatives, column by column, at steps 1e-5 and
    1e-6 of each state's size (truncation against round-off: the better of the two) within
    2e-5 of the column's size (measured worst: 1.1e-5, the compressible fidelity's theta_s
    column, whose gap is linear in the step: a C1 law at the point)."""
    fmu, vr, n = _me3(fmus("IC-3", "3.0", "model-exchange", fidelity), tmp_path,
                      {"y[0]": 0.01, "y[1]": 0.02, "y[5]": 0.1})
    fmu.enterContinuousTimeMode()
    ders, states = [vr[f"der(y[{i}])"] for i in range(n)], [vr[f"y[{i}]"] for i in range(n)]
    y0 = np.array(fmu.getFloat64(states))
    scale = np.zeros(n)
    fmu.getNominalsOfContinuousStates(_ptr(scale), n)

    def gap(j: int, column: np.ndarray, rel: float) -> float:
        h = rel * max(scale[j], abs(y0[j]))
        plus, minus = y0.copy(), y0.copy()
        plus[j] += h
        minus[j] -= h
        fmu.setContinuousStates(_ptr(plus), n)
        dp = np.array(fmu.getFloat64(ders))
        fmu.setContinuousStates(_ptr(minus), n)
        dm = np.array(fmu.getFloat64(ders))
        fmu.setContinuousStates(_ptr(y0), n)
        fd = (dp - dm) / (2 * h)
        return float(np.max(np.abs(column - fd)) / max(np.max(np.abs(fd)), 1e-300))

    for j in range(n):
        column = np.array(fmu.getDirectionalDerivative(ders, [states[j]], [1.0], n))
        coarse, fine = gap(j, column, 1e-5), gap(j, column, 1e-6)
        assert min(coarse, fine) <= 2e-5, (j, coarse, fine)
    with pytest.raises(FMICallException):  # an input as the known: not provided (docs/fmi.md)
        fmu.getDirectionalDerivative(ders, [vr["road.left"]], [1.0], n)
    fmu.terminate()
    fmu.freeInstance()


# The FMI contract (issue 29 section 2, docs/fmi.md "The contract"): the state machine of
# each standard enforced, every input bounded, no step past the stop time or short of t + h.

ERROR = 3  # fmi2Error == fmi3Error


class _Driver:
    """One FMU kind behind the calls its state machine names, FMI 2.0 or 3.0 (FMPy's classes)."""

    def __init__(self, path: Path, tmp: Path, version: str, kind: str, name: str) -> None:
        from fmpy.fmi2 import FMU2Model
        from fmpy.fmi3 import FMU3Model, FMU3Slave

        self.md = read_model_description(str(path))
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}
        self.n = sum(v.name.startswith("y[") for v in self.md.modelVariables)
        self.v2, self.cs = version == "2.0", kind == "co-simulation"
        cls = {(True, True): FMU2Slave, (True, False): FMU2Model, (False, True): FMU3Slave,
               (False, False): FMU3Model}[(self.v2, self.cs)]
        ident = (self.md.coSimulation if self.cs else self.md.modelExchange).modelIdentifier
        self.fmu = cls(guid=self.md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp / name)),
                       modelIdentifier=ident, instanceName=name)
        self.fmu.instantiate()
        self.prefix = "fmi2" if self.v2 else "fmi3"

    def init(self, stop: float | None = None, start: dict[str, float] | None = None) -> None:
        """Instantiated -> Initialization Mode (start values set before it)."""
        for k, v in (start or {}).items():
            self.set({k: v})
        if self.v2:
            self.fmu.setupExperiment(startTime=0.0, stopTime=stop)
            self.fmu.enterInitializationMode()
        else:
            self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop)

    def set(self, values: dict[str, float]) -> None:
        (self.fmu.setReal if self.v2 else self.fmu.setFloat64)([self.vr[k] for k in values], list(values.values()))

    def get(self, names: list[str]) -> list[float]:
        return list((self.fmu.getReal if self.v2 else self.fmu.getFloat64)([self.vr[k] for k in names]))

    def step(self, t: float, h: float) -> None:
        self.fmu.doStep(t, h)

    def derivatives(self) -> np.ndarray:
        d = np.zeros(self.n)
        (self.fmu.getDerivatives if self.v2 else self.fmu.getContinuousStateDerivatives)(_ptr(d), self.n)
        return d

    def indicators(self) -> np.ndarray:
        z = np.zeros(int(self.md.numberOfEventIndicators))
        self.fmu.getEventIndicators(_ptr(z), len(z))
        return z

    def discrete_update(self) -> None:
        (self.fmu.newDiscreteStates if self.v2 else self.fmu.updateDiscreteStates)()

    def set_states(self, x: np.ndarray) -> None:
        self.fmu.setContinuousStates(_ptr(x), self.n)


def _refused(capsys: pytest.CaptureFixture[str], call: Callable[..., Any], *args: Any, says: tuple[str, ...]) -> str:
    """`call(*args)` returns the error status (FMPy raises it) and the logger's message holds `says`."""
    capsys.readouterr()
    with pytest.raises(FMICallException) as e:
        call(*args)
    assert e.value.status == ERROR, e.value
    out = capsys.readouterr().out
    for word in says:
        assert word in out, (word, out)
    return out


@pytest.mark.parametrize(("version", "kind"), [("2.0", "co-simulation"), ("2.0", "model-exchange"),
                                               ("3.0", "co-simulation"), ("3.0", "model-exchange")])
def test_state_machine_enforced(fmus: Callable[..., Path], tmp_path: Path, capsys: pytest.CaptureFixture[str],
                                version: str, kind: str) -> None:
    """Every transition of a normal run works, a sample of the forbidden calls in each mode
    returns the error status with a message naming the call and the mode (the instance
    unchanged: the run goes on), and after terminate, reset gives a fresh run again."""
    path = fmus("IC-3", version, kind)
    assert validate_fmu(str(path)) == []
    d = _Driver(path, tmp_path, version, kind, "sm")
    f, p = d.fmu, d.prefix
    # Instantiated: neither leaving initialization nor terminating nor stepping.
    _refused(capsys, f.exitInitializationMode, says=(f"{p}ExitInitializationMode", "Instantiated"))
    _refused(capsys, f.terminate, says=(f"{p}Terminate", "Instantiated"))
    if d.cs:
        _refused(capsys, d.step, 0.0, 0.01, says=(f"{p}DoStep", "Instantiated"))
    else:
        _refused(capsys, f.enterContinuousTimeMode, says=(f"{p}EnterContinuousTimeMode", "Instantiated"))
    if not d.cs:
        _refused(capsys, d.get, ["y[1]"], says=("y[1] is not available in Instantiated",))
        _refused(capsys, f.getDirectionalDerivative, [d.vr["der(y[5])"]], [d.vr["y[1]"]], [1.0],
                 *([] if d.v2 else [1]), says=(f"{p}GetDirectionalDerivative", "Instantiated"))
    d.init(start=None if d.cs else {"y[1]": 0.02})
    # Initialization Mode: not twice, no setupExperiment (2.0), no step.
    if d.v2:
        _refused(capsys, f.enterInitializationMode, says=("fmi2EnterInitializationMode", "Initialization Mode"))
        _refused(capsys, f.setupExperiment, None, 0.0, says=("fmi2SetupExperiment", "Initialization Mode"))
    else:
        _refused(capsys, f.enterInitializationMode, None, 0.0, says=("fmi3EnterInitializationMode",
                                                                     "Initialization Mode"))
    if d.cs:
        _refused(capsys, d.step, 0.0, 0.01, says=(f"{p}DoStep", "Initialization Mode"))
    else:
        # Allowed there by both standards: the derivatives and indicators of the start state.
        der0, ind0 = d.derivatives(), d.indicators()
        assert np.all(np.isfinite(der0)) and np.any(der0 != 0) and np.all(np.isfinite(ind0))
        n = d.n
        assert d.get(["y[1]", f"der(y[{n // 2 + 1}])"]) == [0.02, der0[n // 2 + 1]]  # the start state's, by name too
        _refused(capsys, d.set_states, np.zeros(d.n), says=(f"{p}SetContinuousStates", "Initialization Mode"))
    f.exitInitializationMode()
    mode = "Step Mode" if d.cs else "Event Mode"
    _refused(capsys, f.exitInitializationMode, says=(f"{p}ExitInitializationMode", mode))
    if d.v2:
        _refused(capsys, f.enterInitializationMode, says=("fmi2EnterInitializationMode", mode))
    else:
        _refused(capsys, f.enterInitializationMode, None, 0.0, says=("fmi3EnterInitializationMode", mode))
    if d.cs:
        for k in range(3):
            d.step(0.01 * k, 0.01)
        assert d.get(["time"])[0] == pytest.approx(0.03)
        if not d.v2:
            _refused(capsys, f.enterStepMode, says=("fmi3EnterStepMode", "Step Mode"))
            _refused(capsys, f.enterEventMode, says=("fmi3EnterEventMode", "Step Mode"))
    else:
        assert np.array_equal(d.derivatives(), der0) and np.array_equal(d.indicators(), ind0)
        # Event Mode: no continuous states set, no integrator step, no second event mode.
        _refused(capsys, d.set_states, np.zeros(d.n), says=(f"{p}SetContinuousStates", "Event Mode"))
        _refused(capsys, f.completedIntegratorStep, says=(f"{p}CompletedIntegratorStep", "Event Mode"))
        _refused(capsys, f.enterEventMode, says=(f"{p}EnterEventMode", "Event Mode"))
        d.discrete_update()
        f.enterContinuousTimeMode()
        # Continuous-Time Mode: time, states, derivatives, integrator steps; no discrete update.
        f.setTime(0.01)
        x = np.zeros(d.n)
        f.getContinuousStates(_ptr(x), d.n)
        x[1] = 0.01
        d.set_states(x)
        assert not np.array_equal(d.derivatives(), der0)
        f.completedIntegratorStep()
        _refused(capsys, d.discrete_update, says=("DiscreteStates", "Continuous-Time Mode"))
        _refused(capsys, f.enterContinuousTimeMode, says=(f"{p}EnterContinuousTimeMode", "Continuous-Time Mode"))
        f.enterEventMode()
        d.discrete_update()
        f.enterContinuousTimeMode()
    f.terminate()
    # Terminated: no step, no second terminate, no inputs; the outputs still readable.
    _refused(capsys, f.terminate, says=(f"{p}Terminate", "Terminated"))
    if d.cs:
        _refused(capsys, d.step, 0.03, 0.01, says=(f"{p}DoStep", "Terminated"))
    else:
        _refused(capsys, f.enterEventMode, says=(f"{p}EnterEventMode", "Terminated"))
    _refused(capsys, d.set, {"lateral": 1.0}, says=("SetReal" if d.v2 else "SetFloat64", "Terminated"))
    assert np.isfinite(d.get(["q.theta_s"])[0])
    # Reset: Instantiated again, a whole run again.
    f.reset()
    _refused(capsys, f.terminate, says=(f"{p}Terminate", "Instantiated"))
    d.init()
    f.exitInitializationMode()
    if d.cs:
        d.set({"lateral": 2.0})
        d.step(0.0, 0.01)
        assert d.get(["q.theta_s"])[0] != 0.0
    else:
        d.discrete_update()
        f.enterContinuousTimeMode()
    f.terminate()
    f.freeInstance()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_inputs_bounded_and_stop_time_kept(fmus: Callable[..., Path], tmp_path: Path,
                                           capsys: pytest.CaptureFixture[str], version: str) -> None:
    """Co-simulation: an input of 1e300 (or 1e20, or NaN, or 11 m of road) is refused naming
    the variable, the instance unchanged and still stepping; a step past the defined stop
    time is refused; the step that ends on it is not."""
    d = _Driver(fmus("IC-3", version), tmp_path, version, "co-simulation", "abuse")
    d.init(stop=0.05)
    d.fmu.exitInitializationMode()
    for name, value, shown in (("road.left", 1e300, "1e+300"), ("road.right", 1e20, "1e+20"),
                               ("road_rate.left", 1e20, "1e+20"),  # before: OK, the body 7e6 m up
                               ("road.left", 11.0, "11 m"), ("road_rate.right", -6000.0, "-6000 m/s"),
                               ("lateral", 200.0, "200 m/s^2"), ("lateral", float("nan"), "nan")):
        out = _refused(capsys, d.set, {name: value}, says=(name, shown))
        assert "value reference" not in out and "input " not in out, out
        assert d.get([name])[0] == 0.0  # not kept
    d.set({"road.left": 9.0, "road_rate.left": 0.0, "lateral": 140.0})  # inside the bounds: kept
    assert d.get(["road.left", "lateral"]) == [9.0, 140.0]
    d.set({"road.left": 0.0, "lateral": 2.0})
    for k in range(5):
        d.step(0.01 * k, 0.01)
    assert d.get(["time"])[0] == pytest.approx(0.05) and d.get(["q.theta_s"])[0] != 0.0
    _refused(capsys, d.step, 0.05, 0.01, says=("past the stop time", "0.05"))
    assert d.get(["time"])[0] == pytest.approx(0.05)
    d.fmu.terminate()
    d.fmu.freeInstance()


def test_input_derivative_beyond_the_bound_refused(fmus: Callable[..., Path], tmp_path: Path,
                                                   capsys: pytest.CaptureFixture[str]) -> None:
    """FMI 2.0: a road whose input derivative takes it past its bound within the step is
    refused at doStep, naming the variable; the instance is still at the step's start."""
    slave = Slave(fmus("IC-3"), tmp_path)
    slave.run(np.linspace(0.0, 0.01, 2), lambda _t: {"lateral": 1.0}, ["q.theta_s"])
    f, vr = slave.fmu, slave.vr
    f.setReal([vr["road.left"]], [0.0])
    f.setRealInputDerivatives([vr["road.left"]], [1], [2000.0])  # 20 m after 0.01 s
    _refused(capsys, f.doStep, 0.01, 0.01, says=("road.left", "step's end"))
    assert f.getReal([0])[0] == pytest.approx(0.01)
    f.setRealInputDerivatives([vr["road.left"]], [1], [1.0])
    f.doStep(0.01, 0.01)
    assert f.getReal([0])[0] == pytest.approx(0.02)
    slave.close()


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_failed_step_is_an_error_never_ok(fmus: Callable[..., Path], tmp_path: Path,
                                         capsys: pytest.CaptureFixture[str], version: str) -> None:
    """A doStep that cannot reach t + h returns the error status (here: the compressible
    model driven 10 m up on the left and down on the right, inside the bounds, empties a
    chamber: measured, the solver gives up at t = 0.024 s), keeps the last good time,
    refuses further steps, and terminates and frees."""
    d = _Driver(fmus("IC-3", version, "co-simulation", "compressible"), tmp_path, version, "co-simulation", "fail")
    d.init()
    d.fmu.exitInitializationMode()
    d.step(0.0, 0.01)
    d.set({"road.left": 10.0, "road.right": -10.0})
    _refused(capsys, d.step, 0.01, 0.5, says=("do step", "simulation failed"))
    assert d.get(["time"])[0] == pytest.approx(0.01)
    _refused(capsys, d.step, 0.01, 0.01, says=("failed step",))
    d.fmu.terminate()
    d.fmu.freeInstance()


def test_input_bounds_come_from_the_plausibility_table() -> None:
    """cpp/fmi/input_bounds.hpp, the FMU's one home of the input bounds, holds 10x the
    usual range of plausibility.py's table for road heights, road rates, accelerations."""
    from hydrolink import plausibility

    text = (Path(__file__).parents[2] / "cpp" / "fmi" / "input_bounds.hpp").read_text()
    assert "constexpr double kInputBoundWidening = 10.0;" in text
    for const, key in (("kRoadHeightBound", "height"), ("kRoadRateBound", "rate (road)"),
                       ("kAccelerationBound", "amplitude (acceleration)")):
        high = plausibility.RANGES[(plausibility.X, key)].high
        assert f"{const} = kInputBoundWidening * {high:.1f};" in text, (const, high)


def test_validity_findings_logged_once_and_valid_output(fmus: Callable[..., Path], tmp_path: Path,
                                                        capsys: pytest.CaptureFixture[str]) -> None:
    """The outputs' validity findings (validity.py's cavitation, large_angle, tyre_lift_off,
    end_stop) are logged as warnings, each once, and the Boolean output `valid` is false
    from the first on, until reset; a gentle run logs none and stays valid."""
    path = fmus("IC-3")
    md = read_model_description(str(path))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    assert [v.type for v in md.modelVariables if v.name == "valid"] == ["Boolean"]
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), unzipdir=str(tmp_path / "valid")),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName="valid")
    fmu.instantiate(loggingOn=True)

    def run(inputs: dict[str, float], steps: int, t0: float = 0.0) -> float:
        fmu.setReal([vr[k] for k in inputs], list(inputs.values()))
        for k in range(steps):
            fmu.doStep(t0 + 0.01 * k, 0.01)
        return t0 + 0.01 * steps

    for gentle in (True, False):
        fmu.setupExperiment(startTime=0.0)
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        capsys.readouterr()
        if gentle:
            run({"lateral": 1.0}, 30)
            assert fmu.getBoolean([vr["valid"]]) == [True] and fmu.getInteger([vr["findings"]]) == [0]
            assert "model validity" not in capsys.readouterr().out
            fmu.terminate()
            fmu.reset()
            continue
        t = run({"road.left": 0.3, "road.right": -0.3}, 30)  # a 0.6 m out-of-phase step: beyond the model
        assert fmu.getBoolean([vr["valid"]]) == [False]
        run({"road.left": 0.0, "road.right": 0.0}, 20, t)
        out = capsys.readouterr().out
        assert fmu.getBoolean([vr["valid"]]) == [False]  # the run had findings
        warnings = [line for line in out.splitlines() if "model validity" in line]
        assert all(line.startswith("[WARNING]") for line in warnings), out
        for what in ("tyre_lift_off: tyre right", "tyre_lift_off: tyre left", "cavitation: a chamber at left",
                     "large_angle: q.theta_s"):
            assert sum(what in line for line in warnings) == 1, (what, out)
        assert len(warnings) == len(set(line.split(": ", 1)[1].split(" (")[0] for line in warnings)), out
        # `findings`: bit k for each validity.CONDITIONS[k] logged
        logged = {line.split("model validity at t = ", 1)[1].split(": ")[1] for line in warnings}
        assert logged >= {"tyre_lift_off", "cavitation", "large_angle"}, logged
        assert fmu.getInteger([vr["findings"]]) == [sum(1 << hl.validity.CONDITIONS.index(c) for c in logged)]
    fmu.terminate()
    fmu.reset()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    assert fmu.getBoolean([vr["valid"]]) == [True] and fmu.getInteger([vr["findings"]]) == [0]  # reset: a new run
    fmu.terminate()
    fmu.freeInstance()


@pytest.mark.parametrize("fidelity", ["incompressible", "compressible"])
def test_findings_are_hl_simulates(tmp_path: Path, fidelity: str, capsys: pytest.CaptureFixture[str]) -> None:
    """The FMU's `findings` on a run are the conditions hl.simulate finds on the same run
    (communication points at its output times), damper_range and turbulent_pipe included,
    which need the orifices' and pipes' flows, no outputs (a multi-stage valve pushed past
    0.5 m/s; a thin oil: Re ~ 5000 in the pipes); turbulent_pipe only where the pipe law is
    laminar, as hl.simulate's."""
    cfg = hl.preset("IC-3").replace(damper="multistage", viscosity=0.02)
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    with hl.validity.collecting():
        ref = hl.simulate(cfg, road=road, t_end=0.6, dt=1e-3, fidelity=fidelity)
    found = {f.condition for f in ref.warnings}
    assert {"damper_range"} <= found and ("turbulent_pipe" in found) == (fidelity == "incompressible"), found
    path = export_fmu(cfg, tmp_path / f"ms_{fidelity}.fmu", fmi_version="2.0", kind="co-simulation", fidelity=fidelity)
    slave = Slave(path, tmp_path, tolerance=1e-8, logging=True)
    slave.run(ref.t, _road_inputs(road), ["q.x_s"])
    bits = slave.fmu.getInteger([slave.vr["findings"]])[0]
    slave.close()
    assert bits == sum(1 << hl.validity.CONDITIONS.index(c) for c in found), (bits, found)
    out = capsys.readouterr().out
    assert "damper_range: multi-stage damper flow at left" in out and "damper_range: multi-stage damper flow at right" in out


@pytest.mark.parametrize("version", ["2.0", "3.0"])
def test_bad_experiment_refused_where_it_is_set(fmus: Callable[..., Path], tmp_path: Path,
                                                capsys: pytest.CaptureFixture[str], version: str) -> None:
    """A tolerance the solvers refuse, or a stop time before the start, is an error of
    setupExperiment (FMI 3.0: enterInitializationMode), naming it, and the instance stays
    Instantiated: a good call after it initialises and runs."""
    d = _Driver(fmus("IC-3", version), tmp_path, version, "co-simulation", "exp")
    f = d.fmu
    call = f.setupExperiment if d.v2 else f.enterInitializationMode
    _refused(capsys, call, 1e-300, 0.0, says=("tolerance = 1e-300 refused", "rtol"))
    _refused(capsys, call, None, 1.0, 0.5, says=("stop time = 0.5", "start time 1"))
    d.init(stop=0.02)
    f.exitInitializationMode()
    d.step(0.0, 0.02)
    f.terminate()
    f.freeInstance()
