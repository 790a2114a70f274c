"""The ``hydrolink`` command: ``info``, ``run``, ``sweep`` and ``check`` of a vehicle file or
a shipped vehicle (``hydrolink --help``). Exit codes: 0 ok, 2 bad input (a bad file, an
argument out of range), 1 a run that failed.

Each subcommand is one function registered with :func:`subcommand` (its name, help and an
``add_arguments(parser)``); another subcommand is one more such function.
"""

from __future__ import annotations

import argparse
import sys
import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Optional, TextIO, Union

import numpy as np
import numpy.typing as npt

from .analysis.frequency_response import linear_transmissibility, transmissibility
from .analysis.modes import modes
from .analysis.static import static_properties
from .config import Config
from .full_vehicle import FullResult, FullVehicle, mode_properties
from ._worker import run_with_activity
from .manoeuvres import MANOEUVRES, ManoeuvreInputs, manoeuvre, manoeuvre_file, road_file
from .simulation import Result, simulate
from .solver import SimulationError
from .vehicle_file import Vehicle, load_vehicle, vehicle_names

#: Exit codes a script can use.
OK, FAILED, BAD_INPUT = 0, 1, 2

#: The roads ``--road`` takes by name (else a file); ``--manoeuvre`` takes none, any of
#: :data:`MANOEUVRES` (scenarios/full_vehicle.py's, the roads among them) or a file.
ROADS = ("none", "bump", "twist", "random")


class BadInput(ValueError):
    """An argument the command cannot use (exit code 2)."""


@dataclass(frozen=True)
class Subcommand:
    """One ``hydrolink`` subcommand: ``run(args) -> exit code``."""

    name: str
    help: str
    description: str
    add_arguments: Callable[[argparse.ArgumentParser], None]
    run: Callable[[argparse.Namespace], int]


#: The subcommands by name, in the order ``hydrolink --help`` lists them.
SUBCOMMANDS: Dict[str, Subcommand] = {}


def subcommand(name: str, help: str, description: str,
               add_arguments: Callable[[argparse.ArgumentParser], None]) -> Callable[[Callable[[argparse.Namespace], int]],
                                                                                      Callable[[argparse.Namespace], int]]:
    """Register ``run(args) -> exit code`` as ``hydrolink <name>``."""
    def register(run: Callable[[argparse.Namespace], int]) -> Callable[[argparse.Namespace], int]:
        SUBCOMMANDS[name] = Subcommand(name, help, description, add_arguments, run)
        return run
    return register


def _vehicle_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("vehicle", metavar="VEHICLE",
                   help=f"a vehicle file (.toml, docs/vehicles.md) or a shipped vehicle: {', '.join(vehicle_names())}")


FIDELITIES = ("incompressible", "compressible")


def _common_arguments(p: argparse.ArgumentParser, out: str, out_default: Optional[Path] = None,
                      fidelity: bool = True) -> None:
    """The arguments the subcommands that compute and write share, one definition each:
    VEHICLE, ``--fidelity`` (unless ``fidelity`` is False) and ``--out`` (``out``: what it
    writes, for its help)."""
    _vehicle_argument(p)
    if fidelity:
        p.add_argument("--fidelity", default="incompressible", choices=FIDELITIES,
                       help="hydraulic model: incompressible (the thesis', default) or compressible")
    p.add_argument("--out", type=Path, default=out_default, help=out)


def _load(name: str) -> Vehicle:
    return load_vehicle(name)  # a VehicleFileError (ValueError) names the file, key and line


def _table(rows: Sequence[Sequence[object]], header: Sequence[str]) -> str:
    cells = [[str(h) for h in header]] + [[c if isinstance(c, str) else f"{c:.6g}" for c in r] for r in rows]
    widths = [max(len(r[i]) for r in cells) for i in range(len(header))]
    lines = ["  ".join(c.rjust(w) if i else c.ljust(w) for i, (c, w) in enumerate(zip(r, widths))) for r in cells]
    lines.insert(1, "  ".join("-" * w for w in widths))
    return "\n".join(lines)


def _label(v: Vehicle) -> str:
    return v.name if isinstance(v, Config) else v.label


# -- info -----------------------------------------------------------------------------------

def _info_arguments(p: argparse.ArgumentParser) -> None:
    _vehicle_argument(p)


def _modes(v: Vehicle, names: Sequence[str]) -> List[List[object]]:
    """Undamped modes of the model linearised at static equilibrium (hl.modes): frequency
    and the coordinate (``names``, in the model's order) holding most of the mode's kinetic
    energy, with its share."""
    m = np.diag(np.asarray(v.model.linearize(False).mass))
    rows: List[List[object]] = []
    for mode in modes(v, damped=False, gravity_roll_moment=False):
        energy = m * mode.shape**2
        rows.append([names[int(np.argmax(energy))], mode.frequency, f"{100 * energy.max() / energy.sum():.0f} %"])
    return rows


@subcommand("info", "static properties, modal frequencies and rates of a vehicle",
            "Static properties at design height (load, rates, roll stiffness), the undamped modes of\n"
            "the model linearised at static equilibrium, and the modal rates.\n\n"
            "examples:\n  hydrolink info IC-3\n  hydrolink info truck\n  hydrolink info my_vehicle.toml",
            _info_arguments)
def info(args: argparse.Namespace) -> int:
    v = _load(args.vehicle)
    e = v.model.equilibrium
    rows = [("load capacity", "load_capacity", "N"), ("suspension rate", "suspension_rate", "N/m"),
            ("static deflection", "static_deflection", "m"), ("roll stiffness", "roll_stiffness", "N m/rad"),
            ("roll stiffness amplification", "roll_stiffness_amplification", "-")]
    if isinstance(v, Config):
        print(f"{v.name}: roll-plane vehicle, layout {v.hydraulic_layout}")
        sp = static_properties(v)
        print(_table([[label, getattr(sp, key), unit] for label, key, unit in rows], ["property", "value", "unit"]))
        stations = ["left", "right"]
        names = ["body bounce", "body roll", "axle bounce", "axle roll"]
    else:
        print(f"{v.label}: full vehicle, layout {v.hydraulic_layout}, {v.model.num_circuits} circuits")
        stations = list(v.stations)
        names = ["body bounce", "body pitch", "body roll"] + [f"{a} axle {m}" for a in v.axle_names
                                                              for m in ("bounce", "roll")]
        assert len(names) == len(v.coordinates)
        per_axle = static_properties(v)
        print("at design height, per axle (the other stations held there):")
        print(_table([[label] + [getattr(p, key) for p in per_axle.values()] + [unit] for label, key, unit in rows],
                     ["property", *per_axle, "unit"]))
        print()
        props = mode_properties(v)
        print(_table([[mode, p["stiffness"], p["damping"]] for mode, p in props.items()],
                     ["mode", "rate (N/m or N m/rad)", "damping at 0.1 m/s or rad/s"]))
    print()
    print("static equilibrium per station:")
    print(_table([[s, 1e3 * e.deflection[i], e.p2[i] / 1e5, e.tyre_load[i] / 1e3] for i, s in enumerate(stations)],
                 ["station", "deflection [mm]", "p_II [bar abs]", "tyre load [kN]"]))
    print()
    print("undamped modes (linearised at static equilibrium, no gravity moment):")
    print(_table(_modes(v, names), ["mode (largest share)", "frequency [Hz]", "share"]))
    return OK


# -- run ------------------------------------------------------------------------------------

def _run_arguments(p: argparse.ArgumentParser) -> None:
    _common_arguments(p, "the Rerun recording to write (a PNG of the same name beside it); default out/run.rrd",
                      Path("out/run.rrd"))
    p.add_argument("--road", default="none", metavar="ROAD",
                   help=f"road input: {', '.join(ROADS)} (a 0.05 m bump under the left wheels, a twist: FL and "
                        "RR up, the asphalt random road: two correlated tracks; default none), or a road file: "
                        "a CSV profile ('x [m], left [mm], right [mm]' or 't [s], left [m], right [m]'; "
                        "e.g. --road measured.csv) or an OpenCRG surface (--road track.crg: each axle's wheel "
                        "tracks sampled at its tyres' half tracks)")
    p.add_argument("--road-units", default=None, metavar="COLUMN=UNIT,...",
                   help="units of road CSV columns whose header names none, or overriding it "
                        "(e.g. --road-units x=m,left=mm,right=mm)")
    p.add_argument("--road-increment", type=float, default=None, metavar="M",
                   help="m, sampling step along an OpenCRG reference line (default the file's; "
                        "e.g. --road-increment 0.1)")
    p.add_argument("--manoeuvre", default="none", metavar="MANOEUVRE",
                   help=f"accelerations, or any manoeuvre of scenarios/full_vehicle.py: {', '.join(MANOEUVRES)} "
                        "(braking 0.3 g, acceleration 0.15 g, a 2.5 m/s^2 turn, a lane change, braking in a "
                        "turn; twist, bump and random are the roads of --road), none (default), or a CSV of "
                        "a_x(t) and/or a_y(t) (e.g. --manoeuvre brake.csv with the header 't [s], a_x [m/s^2], "
                        "a_y [g]')")
    p.add_argument("--manoeuvre-units", default=None, metavar="COLUMN=UNIT,...",
                   help="units of manoeuvre CSV columns whose header names none (e.g. --manoeuvre-units t=s,a_y=g)")
    p.add_argument("--speed", type=float, default=20.0,
                   help="m/s (default 20): meets a distance profile (a road file, the random road) and delays "
                        "the rear wheels by wheelbase / speed")
    p.add_argument("--t-end", type=float, default=None,
                   help="s, simulated time (default: the inputs'; a road file's: until the front wheels reach its end)")
    p.add_argument("--dt", type=float, default=2e-3, help="s, output step (default 0.002)")


def _units(option: str, text: Optional[str]) -> Optional[Dict[str, str]]:
    """``x=m,left=mm`` -> {"x": "m", "left": "mm"}; BadInput naming ``option`` otherwise."""
    if text is None:
        return None
    out: Dict[str, str] = {}
    for item in text.split(","):
        column, sep, unit = (part.strip() for part in item.partition("="))
        if not (sep and column and unit):
            raise BadInput(f"{option}: {item.strip()!r} in {text!r}; expected COLUMN=UNIT[,COLUMN=UNIT...], "
                           "e.g. x=m,left=mm,right=mm")
        out[column] = unit
    return out


def _input_file(option: str, value: str, kinds: Sequence[str]) -> Path:
    """``value`` of ``option`` as an existing file; BadInput naming both otherwise."""
    p = Path(value)
    if not p.is_file():
        raise BadInput(f"{option}: {value!r} is neither one of {', '.join(kinds)} nor a file "
                       f"({'a directory' if p.is_dir() else 'no such file'})")
    return p


def _inputs(args: argparse.Namespace, vehicle: Vehicle) -> tuple[ManoeuvreInputs, float]:
    """The run's inputs and t_end from --road, --manoeuvre (each a name or a file), --speed, --t-end."""
    if args.road == "none" and args.manoeuvre == "none":
        raise BadInput("run: expected --road or --manoeuvre (or both), got neither")
    parts: List[tuple[str, ManoeuvreInputs, float]] = []
    if args.road in ROADS:
        if args.road != "none":
            parts.append(("--road", *manoeuvre(args.road, speed=args.speed)))
    else:
        path = _input_file("--road", args.road, ROADS)
        try:
            parts.append(("--road", *road_file(path, vehicle, args.speed, _units("--road-units", args.road_units),
                                               args.road_increment)))
        except ImportError as e:  # pyopencrg missing: the file cannot be read here
            raise BadInput(f"--road {path}: {e}") from None
    if args.road in ROADS and (args.road_units is not None or args.road_increment is not None):
        raise BadInput(f"--road-units, --road-increment: read a road file; --road is {args.road!r}")
    if args.manoeuvre in MANOEUVRES or args.manoeuvre == "none":
        if args.manoeuvre_units is not None:
            raise BadInput(f"--manoeuvre-units: reads a manoeuvre CSV; --manoeuvre is {args.manoeuvre!r}")
        if args.manoeuvre != "none":
            parts.append(("--manoeuvre", *manoeuvre(args.manoeuvre, speed=args.speed)))
    else:
        path = _input_file("--manoeuvre", args.manoeuvre, ("none",) + MANOEUVRES)
        parts.append(("--manoeuvre", *manoeuvre_file(path, _units("--manoeuvre-units", args.manoeuvre_units))))
    inputs: ManoeuvreInputs = {}
    given: Dict[str, str] = {}
    for option, part, _ in parts:
        for key in ("road", "lateral", "longitudinal"):
            if key in part and key in given:
                raise BadInput(f"{given[key]} {getattr(args, given[key][2:])} and {option} "
                               f"{getattr(args, option[2:])} both give the {key} input; expected one of them")
            if key in part:
                given[key] = option
        inputs.update(part)
    t_end = max(t for _, _, t in parts)
    return inputs, args.t_end if args.t_end is not None else t_end


def _name(value: str) -> str:
    """A road or manoeuvre for a title: a name, or a file's name without its folder."""
    return value if value in ROADS or value in MANOEUVRES else Path(value).name


def _peaks(res: Union[Result, FullResult]) -> List[List[object]]:
    """The key peaks |.| of a run: body motions, tyre forces over static, strut deflections."""
    rows: List[List[object]] = [["bounce", 1e3 * np.abs(res.bounce).max(), "mm"]]
    if isinstance(res, FullResult):
        rows.append(["pitch", np.degrees(np.abs(res.pitch).max()), "deg"])
    rows.append(["roll", np.degrees(np.abs(res.roll).max()), "deg"])
    if isinstance(res, FullResult):
        stations = res.vehicle.stations
        return (rows + [[f"tyre force over static {s}", np.abs(res.tyre_force[:, i]).max() / 1e3, "kN"]
                        for i, s in enumerate(stations)]
                + [[f"strut deflection {s}", 1e3 * np.abs(res.z[:, i]).max(), "mm"] for i, s in enumerate(stations)])
    return rows + [["tyre force over static", np.abs(res.tyre_force).max() / 1e3, "kN"],
                   ["strut deflection", 1e3 * np.abs(res.z).max(), "mm"]]


#: Simulated time [s] from which ``hydrolink run`` shows that it is working (on a terminal).
LONG_RUN = 20.0


@subcommand("run", "simulate a vehicle on a road and/or through a manoeuvre; write .rrd and .png",
            "Simulate from static equilibrium and print the peaks; writes the Rerun recording\n"
            "(--out) and a PNG of the body's motion beside it. Roads and manoeuvres by name or\n"
            "from files (docs/roads.md); a run of 20 s simulated or more shows an activity bar\n"
            "with the elapsed time on a terminal.\n\n"
            "examples:\n  hydrolink run truck --manoeuvre turn --out out/truck_turn.rrd\n"
            "  hydrolink run offroad-x --manoeuvre twist --t-end 3\n"
            "  hydrolink run IC-3 --road bump --manoeuvre lane-change\n"
            "  hydrolink run truck --road measured.csv --speed 15 --manoeuvre brake.csv\n"
            "  hydrolink run truck --road profile.csv --road-units x=m,left=mm,right=mm\n"
            "  hydrolink run offroad-x --road track.crg --speed 10 --road-increment 0.1",
            _run_arguments)
def run(args: argparse.Namespace) -> int:
    from .output import plotting, recording  # matplotlib and Rerun: imported when used
    v = _load(args.vehicle)
    inputs, t_end = _inputs(args, v)
    if not (t_end > 0 and np.isfinite(t_end)):
        raise BadInput(f"--t-end: expected a time > 0 s, got {t_end!r}")
    label = _label(v)
    panels: List[tuple[str, str, Callable[[Any], npt.ArrayLike]]] = [("Bounce [mm]", "body bounce", lambda r: 1e3 * r.bounce)]
    # a long run shows that it is working (on a terminal only: no redraws in a log)
    desc, progress = f"{label}: simulating {t_end:g} s", None if t_end >= LONG_RUN else False
    if isinstance(v, Config) and "longitudinal" in inputs:
        raise BadInput(f"--manoeuvre {args.manoeuvre}: a roll-plane vehicle has no pitch (no longitudinal input); "
                       "use a full vehicle")
    vehicle = v
    # one axle meets its road and a_y; the speed and the rear tracks are for the axles behind
    given = inputs if isinstance(v, FullVehicle) else {k: x for k, x in inputs.items() if k in ("road", "lateral")}
    res: Union[Result, FullResult] = run_with_activity(
        lambda: simulate(vehicle, t_end=t_end, dt=args.dt, fidelity=args.fidelity, **given), desc=desc, progress=progress)
    if isinstance(res, FullResult):
        rrd = recording.record_runs(args.out, {label: res}, "hydrolink_run")
        panels.append(("Pitch [deg]", "body pitch, + lifts the front", lambda r: np.degrees(r.pitch)))
    else:
        rrd = recording.record_runs(args.out, {label: res}, "hydrolink_run")
    panels.append(("Roll [deg]", "body roll, + lifts the right", lambda r: np.degrees(r.roll)))
    print(_table(_peaks(res), ["peak |.|", "value", "unit"]))
    title = f"{label}: {' + '.join(_name(x) for x in (args.road, args.manoeuvre) if x != 'none')}"
    fig = plotting.time_histories({label: res}, panels, title)
    png = plotting.save(fig, Path(args.out).with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return OK


# -- sweep ----------------------------------------------------------------------------------

#: The sweep's modes: the roll plane's bounce and roll, the full vehicle's heave, roll, pitch,
#: warp (hl.transmissibility's); "heave" of a roll-plane vehicle is its bounce.
SWEEP_MODES = ("roll", "heave", "pitch", "warp", "bounce")


def _sweep_arguments(p: argparse.ArgumentParser) -> None:
    _common_arguments(p, "the PNG to write (default out/sweep_<vehicle>_<mode>.png)", fidelity=False)
    p.add_argument("--mode", default="roll", choices=SWEEP_MODES,
                   help="road pattern: roll (left against right, default), heave/bounce (in phase); full "
                        "vehicles also pitch (front against rear) and warp (diagonal)")
    p.add_argument("--f-min", type=float, default=0.3, help="Hz (default 0.3)")
    p.add_argument("--f-max", type=float, default=20.0, help="Hz (default 20)")
    p.add_argument("--points", type=int, default=25, help="frequencies, log-spaced (default 25)")
    p.add_argument("--amplitude", type=float, default=0.01, help="m, road amplitude (default 0.01)")
    p.add_argument("--linear", action="store_true", help="the linearised model's response (fast) instead of time integration")


@subcommand("sweep", "transmissibility of a vehicle (roll plane or full): a table and a PNG",
            "Steady-state transmissibility under a harmonic road (time integration to steady state\n"
            "in parallel C++ threads, or --linear): the body's (sprung) and the axles' (unsprung)\n"
            "amplitude of the mode's coordinate over the road's (hl.Transmissibility). Roll-plane\n"
            "vehicles: bounce (heave) and roll; full vehicles: heave, roll, pitch and warp.\n\n"
            "examples:\n  hydrolink sweep IC-3 --mode roll\n  hydrolink sweep unconnected --mode bounce --linear\n"
            "  hydrolink sweep truck --mode pitch --f-max 15",
            _sweep_arguments)
def sweep(args: argparse.Namespace) -> int:
    from .output import plotting
    v = _load(args.vehicle)
    if not (0 < args.f_min < args.f_max) or args.points < 2:
        raise BadInput(f"--f-min, --f-max, --points: expected 0 < f-min < f-max and points >= 2, "
                       f"got {args.f_min!r}, {args.f_max!r}, {args.points!r}")
    mode = args.mode
    if isinstance(v, Config):
        mode = "bounce" if mode == "heave" else mode
        if mode not in ("bounce", "roll"):
            raise BadInput(f"--mode: {mode!r} needs a full vehicle; {args.vehicle} is a roll-plane vehicle "
                           "(expected bounce, heave or roll)")
    elif mode == "bounce":
        mode = "heave"
    name = _label(v)
    freqs = np.geomspace(args.f_min, args.f_max, args.points)
    tr = (linear_transmissibility(v, freqs, mode) if args.linear
          else transmissibility(v, freqs, mode, amplitude=args.amplitude))
    print(_table([[f, s, u] for f, s, u in zip(tr.freq, tr.sprung, tr.unsprung)],
                 ["frequency [Hz]", f"sprung T_{mode}", f"unsprung T_{mode}"]))
    fig, ax = plotting.pyplot.subplots(figsize=(7, 4))
    ax.loglog(tr.freq, tr.sprung, "o-", ms=3, label="sprung (body)")
    ax.loglog(tr.freq, tr.unsprung, "s-", ms=3, label="unsprung (axles)")
    ax.set_xlabel("Frequency [Hz]")
    ax.set_ylabel("Transmissibility [-]")
    ax.set_title(f"{name}: {mode} transmissibility{' (linearised)' if args.linear else ''}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = plotting.save(fig, args.out or Path("out") / f"sweep_{name}_{mode}.png")
    print(f"wrote {png}")
    return OK


# -- check ----------------------------------------------------------------------------------

def _check_arguments(p: argparse.ArgumentParser) -> None:
    _vehicle_argument(p)
    p.add_argument("--strict", action="store_true",
                   help="treat every warning (a value outside its usual range: a wrong unit?) as an error: exit 2")


@subcommand("check", "validate a vehicle file (keys, units, ranges, circuits, static equilibrium)",
            "Read the file as 'hydrolink run' would: every key, unit and range, the circuits, and\n"
            "the static equilibrium. Prints every warning (a value outside its usual range, at\n"
            "file:line: key), then 'ok' or the first error (file:line: key: what). --strict: any\n"
            "warning fails the check (exit 2), for scripts and CI.\n\n"
            "examples:\n  hydrolink check my_vehicle.toml\n  hydrolink check --strict truck",
            _check_arguments)
def check(args: argparse.Namespace) -> int:
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        v = _load(args.vehicle)
    for w in caught:
        _show_warning(w.message, w.category, w.filename, w.lineno)
    n = len(caught)
    if n and args.strict:
        print(f"hydrolink check: {n} warning{'s' if n > 1 else ''} (--strict: treated as errors)", file=sys.stderr)
        return BAD_INPUT
    kind = "roll-plane" if isinstance(v, Config) else f"full vehicle, layout {v.hydraulic_layout}"
    tail = f", {n} warning{'s' if n > 1 else ''}" if n else ""
    print(f"{args.vehicle}: ok ({_label(v)}, {kind}{tail})")
    return OK


# -- export-fmu -----------------------------------------------------------------------------

def _export_fmu_arguments(p: argparse.ArgumentParser) -> None:
    _common_arguments(p, "the .fmu to write (default out/fmu/<vehicle>.fmu)")
    p.add_argument("--fmi-version", choices=("3.0", "2.0"), default="3.0", help="FMI version (default 3.0)")
    p.add_argument("--kind", choices=("co-simulation", "model-exchange"), default="co-simulation",
                   help="FMU kind (default co-simulation)")


@subcommand("export-fmu", "write an FMI 3.0 or 2.0 FMU of a vehicle (docs/fmi.md)",
            "A Functional Mock-up Unit any FMI importer runs (FMPy, Simulink, Dymola, ...): the\n"
            "vehicle's parameters as FMU parameters, the road under each wheel and a_y (a full\n"
            "vehicle: also a_x) as inputs, motions, pressures, forces and damper stages as outputs.\n"
            "Roll-plane and full vehicles.\n\n"
            "examples:\n  hydrolink export-fmu IC-3\n  hydrolink export-fmu truck\n"
            "  hydrolink export-fmu my_vehicle.toml --fmi-version 2.0 "
            "--kind model-exchange --out out/my.fmu",
            _export_fmu_arguments)
def export_fmu_command(args: argparse.Namespace) -> int:
    from .fmi import export_fmu
    v = _load(args.vehicle)
    out = args.out or Path("out") / "fmu" / f"{Path(args.vehicle).stem}.fmu"
    path = export_fmu(v, out, fmi_version=args.fmi_version, kind=args.kind, fidelity=args.fidelity)
    print(f"wrote {path} (FMI {args.fmi_version} {args.kind}, {args.fidelity})")
    return OK


# -- main -----------------------------------------------------------------------------------

def _show_warning(message: Warning | str, category: type[Warning], filename: str, lineno: int,
                  file: Optional[TextIO] = None, line: Optional[str] = None) -> None:
    """A warning (a model-validity finding) as one line for the command's user, not the
    source line that raised it."""
    print(f"hydrolink: {category.__name__}: {message}", file=file or sys.stderr)


def parser() -> argparse.ArgumentParser:
    """The ``hydrolink`` argument parser with every registered subcommand."""
    ap = argparse.ArgumentParser(
        prog="hydrolink", formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Interconnected hydro-pneumatic suspensions: vehicles from files (docs/vehicles.md).",
        epilog="examples:\n  hydrolink info truck\n  hydrolink run truck --manoeuvre turn --out out/truck.rrd\n"
               "  hydrolink sweep IC-3 --mode roll\n  hydrolink check my_vehicle.toml\n"
               "  hydrolink export-fmu IC-3 --fmi-version 2.0\n\n"
               "exit codes: 0 ok, 2 bad input (file or arguments), 1 a run that failed")
    sub = ap.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for c in SUBCOMMANDS.values():
        p = sub.add_parser(c.name, help=c.help, description=c.description,
                           formatter_class=argparse.RawDescriptionHelpFormatter)
        c.add_arguments(p)
        p.set_defaults(_run=c.run)
    return ap


def main(argv: Optional[Sequence[str]] = None) -> int:
    """``hydrolink ...``: the exit code (0 ok, 2 bad input, 1 failed run)."""
    try:
        args = parser().parse_args(argv)
    except SystemExit as e:  # argparse: --help (0) or a usage error (2)
        return int(e.code) if isinstance(e.code, int) else BAD_INPUT
    command: Callable[[argparse.Namespace], int] = args._run
    try:
        with warnings.catch_warnings():  # restores showwarning: an in-process caller keeps its own
            warnings.showwarning = _show_warning
            return command(args)
    except SimulationError as e:
        print(f"hydrolink {args.command}: the run failed: {e}", file=sys.stderr)
        return FAILED
    except ValueError as e:
        print(f"hydrolink {args.command}: {e}", file=sys.stderr)
        return BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
