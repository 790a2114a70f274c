"""The ``hydrolink`` command: ``info``, ``run``, ``sweep`` and ``check`` of a vehicle file or
a shipped vehicle (``hydrolink --help``). Exit codes: 0 ok, 2 bad input (a bad file, an
argument out of range), 1 a run that failed.

Each subcommand is one function registered with :func:`subcommand` (its name, help and an
``add_arguments(parser)``); another subcommand is one more such function.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Dict, List, Optional

import numpy as np

from .analysis.frequency_response import linear_transmissibility, transmissibility
from .analysis.static import static_properties
from .config import Config
from .full_vehicle import COORDINATES, STATIONS, FullResult, FullVehicle, mode_properties, simulate_full
from .manoeuvres import ManoeuvreInputs, manoeuvre
from .simulation import SimulationError, simulate
from .vehicle_file import Vehicle, load_vehicle, vehicle_names

#: Exit codes a script can use.
OK, FAILED, BAD_INPUT = 0, 1, 2

ROADS = ("none", "bump", "twist", "random")
ACCELERATIONS = ("none", "braking", "acceleration", "turn", "lane-change", "combined")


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
    """Undamped modes of the model linearised at static equilibrium: frequency and the
    coordinate holding most of the mode's kinetic energy."""
    lin = v.model.linearize(False)
    m, k = np.asarray(lin.mass), np.asarray(lin.stiffness)
    mi = np.diag(1.0 / np.sqrt(np.diag(m)))
    w2, shapes = np.linalg.eigh(mi @ k @ mi)
    rows: List[List[object]] = []
    for w, col in zip(w2, shapes.T):
        share = col**2 / np.sum(col**2)
        i = int(np.argmax(share))
        rows.append([names[i], float(np.sqrt(w) / (2 * np.pi)) if w > 0 else float("nan"), f"{100 * share[i]:.0f} %"])
    return rows


@subcommand("info", "static properties, modal frequencies and rates of a vehicle",
            "Static properties at design height (load, rates, roll stiffness), the undamped modes of\n"
            "the model linearised at static equilibrium, and the modal rates.\n\n"
            "examples:\n  hydrolink info IC-3\n  hydrolink info truck\n  hydrolink info my_vehicle.toml",
            _info_arguments)
def info(args: argparse.Namespace) -> int:
    v = _load(args.vehicle)
    e = v.model.equilibrium
    if isinstance(v, Config):
        print(f"{v.name}: roll-plane vehicle, layout {v.hydraulic_layout}")
        sp = static_properties(v)
        print(_table([["load capacity", sp.load_capacity, "N"], ["suspension rate", sp.suspension_rate, "N/m"],
                      ["static deflection", sp.static_deflection, "m"], ["roll stiffness", sp.roll_stiffness, "N m/rad"],
                      ["roll stiffness amplification", sp.roll_stiffness_amplification, "-"]],
                     ["property", "value", "unit"]))
        stations = ["left", "right"]
        names = ["body bounce", "body roll", "axle bounce", "axle roll"]
    else:
        print(f"{v.label}: full vehicle, layout {v.hydraulic_layout}, {v.model.num_circuits} circuits")
        stations = list(STATIONS)
        names = ["body bounce", "body pitch", "body roll", "front axle bounce", "front axle roll", "rear axle bounce",
                 "rear axle roll"]
        assert len(names) == len(COORDINATES)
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
    p.add_argument("--road", default="none", choices=ROADS,
                   help="road input: a 0.05 m bump under the left wheels, a twist (FL and RR up), the asphalt "
                        "random road (two correlated tracks), or none (default)")
    p.add_argument("--manoeuvre", default="none", choices=ACCELERATIONS,
                   help="accelerations: braking 0.3 g, acceleration 0.15 g, a 2.5 m/s^2 turn, a lane change, "
                        "braking in a turn (combined), or none (default)")
    p.add_argument("--speed", type=float, default=20.0, help="m/s, for the rear wheels' delay and the random road")
    p.add_argument("--t-end", type=float, default=None, help="s, simulated time (default: the inputs')")
    p.add_argument("--dt", type=float, default=2e-3, help="s, output step (default 0.002)")


def _inputs(args: argparse.Namespace) -> tuple[ManoeuvreInputs, float]:
    if args.road == "none" and args.manoeuvre == "none":
        raise BadInput("run: expected --road or --manoeuvre (or both), got neither")
    inputs: ManoeuvreInputs = {}
    t_end = 0.0
    for name in (args.road, args.manoeuvre):
        if name != "none":
            part, t = manoeuvre(name, speed=args.speed)
            inputs.update(part)
            t_end = max(t_end, t)
    return inputs, args.t_end if args.t_end is not None else t_end


@subcommand("run", "simulate a vehicle on a road and/or through a manoeuvre; write .rrd and .png",
            "Simulate from static equilibrium and print the peaks; writes the Rerun recording\n"
            "(--out) and a PNG of the body's motion beside it.\n\n"
            "examples:\n  hydrolink run truck --manoeuvre turn --out out/truck_turn.rrd\n"
            "  hydrolink run offroad-x --road twist --t-end 3\n"
            "  hydrolink run IC-3 --road bump --manoeuvre lane-change",
            _run_arguments)
def run(args: argparse.Namespace) -> int:
    from .output import plotting, recording  # matplotlib and Rerun: imported when used
    v = _load(args.vehicle)
    inputs, t_end = _inputs(args)
    if not (t_end > 0 and np.isfinite(t_end)):
        raise BadInput(f"--t-end: expected a time > 0 s, got {t_end!r}")
    label = _label(v)
    if isinstance(v, Config):
        if "longitudinal" in inputs:
            raise BadInput(f"--manoeuvre {args.manoeuvre}: a roll-plane vehicle has no pitch (no longitudinal input); "
                           "use a full vehicle")
        res_rp = simulate(v, road=inputs.get("road"), lateral=inputs.get("lateral"), t_end=t_end, dt=args.dt,
                          fidelity=args.fidelity)
        rrd = recording.record_runs(args.out, {label: res_rp}, "hydrolink_run")
        print(_table([["bounce", 1e3 * np.abs(res_rp.bounce).max(), "mm"],
                      ["roll", np.degrees(np.abs(res_rp.roll).max()), "deg"],
                      ["tyre force over static", np.abs(res_rp.tyre_force).max() / 1e3, "kN"],
                      ["strut deflection", 1e3 * np.abs(res_rp.z).max(), "mm"]], ["peak |.|", "value", "unit"]))
        panels_rp = [("Bounce [mm]", "body bounce", lambda r: 1e3 * r.bounce),
                     ("Roll [deg]", "body roll", lambda r: np.degrees(r.roll))]
        fig = plotting.time_histories({label: res_rp}, panels_rp, f"{label}: {args.road} road, {args.manoeuvre}")
    else:
        res = simulate_full(v, t_end=t_end, dt=args.dt, fidelity=args.fidelity, **inputs)
        rrd = recording.record_full_runs(args.out, {label: res}, "hydrolink_run")
        print(_table([["bounce", 1e3 * np.abs(res.bounce).max(), "mm"],
                      ["pitch", np.degrees(np.abs(res.pitch).max()), "deg"],
                      ["roll", np.degrees(np.abs(res.roll).max()), "deg"]]
                     + [[f"tyre force over static {s}", np.abs(res.tyre_force[:, i]).max() / 1e3, "kN"]
                        for i, s in enumerate(STATIONS)]
                     + [[f"strut deflection {s}", 1e3 * np.abs(res.z[:, i]).max(), "mm"] for i, s in enumerate(STATIONS)],
                     ["peak |.|", "value", "unit"]))
        panels: List[tuple[str, str, Callable[[FullResult], object]]] = [
            ("Bounce [mm]", "body bounce", lambda r: 1e3 * r.bounce),
            ("Pitch [deg]", "body pitch, + lifts the front", lambda r: np.degrees(r.pitch)),
            ("Roll [deg]", "body roll, + lifts the right", lambda r: np.degrees(r.roll))]
        fig = plotting.time_histories({label: res}, panels, f"{label}: {args.road} road, {args.manoeuvre}")  # type: ignore[arg-type]
    png = plotting.save(fig, Path(args.out).with_suffix(".png"))
    print(f"wrote {rrd} and {png}")
    return OK


# -- sweep ----------------------------------------------------------------------------------

def _sweep_arguments(p: argparse.ArgumentParser) -> None:
    _common_arguments(p, "the PNG to write (default out/sweep_<vehicle>_<mode>.png)", fidelity=False)
    p.add_argument("--mode", default="roll", choices=("bounce", "roll"), help="in-phase (bounce) or out-of-phase (roll) road")
    p.add_argument("--f-min", type=float, default=0.3, help="Hz (default 0.3)")
    p.add_argument("--f-max", type=float, default=20.0, help="Hz (default 20)")
    p.add_argument("--points", type=int, default=25, help="frequencies, log-spaced (default 25)")
    p.add_argument("--amplitude", type=float, default=0.01, help="m, road amplitude (default 0.01)")
    p.add_argument("--linear", action="store_true", help="the linearised model's response (fast) instead of time integration")


@subcommand("sweep", "transmissibility of a roll-plane vehicle: a table and a PNG",
            "Steady-state transmissibility under a harmonic road (time integration to steady state\n"
            "in parallel C++ threads, or --linear). Roll-plane vehicles (the core's steady-state\n"
            "sweep is one-axle).\n\n"
            "examples:\n  hydrolink sweep IC-3 --mode roll\n  hydrolink sweep unconnected --mode bounce --linear",
            _sweep_arguments)
def sweep(args: argparse.Namespace) -> int:
    from .output import plotting
    v = _load(args.vehicle)
    if not isinstance(v, Config):
        raise BadInput(f"sweep: {args.vehicle} is a full vehicle; the steady-state sweep takes roll-plane vehicles "
                       "(type = 'roll-plane'); use 'hydrolink run' for a full vehicle")
    if not (0 < args.f_min < args.f_max) or args.points < 2:
        raise BadInput(f"--f-min, --f-max, --points: expected 0 < f-min < f-max and points >= 2, "
                       f"got {args.f_min!r}, {args.f_max!r}, {args.points!r}")
    freqs = np.geomspace(args.f_min, args.f_max, args.points)
    tr = (linear_transmissibility(v, freqs, args.mode) if args.linear
          else transmissibility(v, freqs, args.mode, amplitude=args.amplitude))
    print(_table([[f, s, u] for f, s, u in zip(tr.freq, tr.sprung, tr.unsprung)],
                 ["frequency [Hz]", f"sprung T_{args.mode}", f"unsprung T_{args.mode}"]))
    fig, ax = plotting.pyplot.subplots(figsize=(7, 4))
    ax.loglog(tr.freq, tr.sprung, "o-", ms=3, label="sprung")
    ax.loglog(tr.freq, tr.unsprung, "s-", ms=3, label="unsprung")
    ax.set_xlabel("Frequency [Hz]")
    ax.set_ylabel("Transmissibility [-]")
    ax.set_title(f"{v.name}: {args.mode} transmissibility{' (linearised)' if args.linear else ''}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend()
    fig.tight_layout()
    png = plotting.save(fig, args.out or Path("out") / f"sweep_{v.name}_{args.mode}.png")
    print(f"wrote {png}")
    return OK


# -- check ----------------------------------------------------------------------------------

@subcommand("check", "validate a vehicle file (keys, units, ranges, circuits, static equilibrium)",
            "Read the file as 'hydrolink run' would: every key, unit and range, the circuits, and\n"
            "the static equilibrium. Prints 'ok' or the first error (file:line: key: what).\n\n"
            "examples:\n  hydrolink check my_vehicle.toml\n  hydrolink check truck",
            _info_arguments)
def check(args: argparse.Namespace) -> int:
    v = _load(args.vehicle)
    kind = "roll-plane" if isinstance(v, Config) else f"full vehicle, layout {v.hydraulic_layout}"
    print(f"{args.vehicle}: ok ({_label(v)}, {kind})")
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
        return command(args)
    except SimulationError as e:
        print(f"hydrolink {args.command}: the run failed: {e}", file=sys.stderr)
        return FAILED
    except ValueError as e:
        print(f"hydrolink {args.command}: {e}", file=sys.stderr)
        return BAD_INPUT


if __name__ == "__main__":
    sys.exit(main())
