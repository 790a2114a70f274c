"""The thesis' Chapter 4 studies as functions: each runs the chosen suspensions through one
input and returns their results, so the scenario scripts and the reproduction report run
exactly the same thing. Inputs whose shapes were lost with the figures use the documented
defaults of hydrolink.excitation."""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any, Dict, Iterable, Optional, Tuple, TypedDict, Union

import numpy as np
import numpy.typing as npt

from .. import excitation
from .._typing import FloatArray
from ..config import DISPLAY_NAMES, G, PRESETS, Config
from .presets import preset
from ..full_vehicle import FullResult, FullVehicle
from ..simulation import Result, simulate
from ..validity import collecting

if TYPE_CHECKING:
    from ..analysis.frequency_response import Transmissibility
    from ..output.plotting import Panel

#: Default inputs of the studies (the thesis' where it says, ours where the figure is lost).
INPUTS: Dict[str, Dict[str, float]] = {
    "steady_turn": dict(amplitude=2.5, rate=4.0, start=0.5),      # Fig 4.1: 2.5 m/s^2 stated
    "lane_change": dict(amplitude=0.3 * G, frequency=0.3, cycles=1.0, start=0.5),  # Fig 4.2: 0.3 g, 0.3 Hz
    "in_phase_bump": dict(height=0.05, duration=0.2, start=0.1),   # Fig 4.4: shape only
    "out_of_phase_bump": dict(height=0.05, duration=0.2, start=0.1),
    "right_wheel_step": dict(height=0.05, rate=30.0, start=0.1),   # Fig 4.5: shape only
}
DURATION = {"steady_turn": 8.0, "lane_change": 10.0, "in_phase_bump": 4.0, "out_of_phase_bump": 4.0,
            "right_wheel_step": 4.0}
#: The methods the reproduction's numbers are computed with, per fidelity: the methods they
#: were first computed with, not method=None's (tsit5, rodas5p since issue 17). At rtol 1e-8
#: every method gives the same thesis rows to the digits printed, but the identification fits
#: (0 degrees of freedom) land elsewhere within their uncertainty when the integrator's 1e-8
#: level error changes: dopri5 moved the identified bump height from 0.0140 to 0.0122 m.
METHODS = {"incompressible": "adams", "compressible": "bdf"}
#: The sweep settings the reproduction's transmissibilities are computed with: every frequency
#: from rest at rtol 1e-8, hl.transmissibility's defaults until issue 17. Its defaults now
#: continue each frequency from the previous one's steady state at rtol 1e-6, which agrees with
#: these within the steady-state tolerance (1e-3) but not to the digits the report prints.
SWEEP_SETTINGS: Dict[str, Any] = {"rtol": 1e-8, "atol": 1e-10, "chain_length": 1}


#: Figure panels (y label, title, getter), table columns (key, header, unit, format) and
#: titles of each study, shared by the scenario scripts and the reproduction report.
PANELS: Dict[str, list[Panel]] = {
    "steady_turn": [
        (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.6)", lambda r: r.roll),
        (r"$\dot{\theta}_s$ [rad/s]", "Roll velocity of the sprung mass (Fig 4.7)", lambda r: r.qd[:, 1]),
        (r"$\theta_u$ [rad]", "Roll angle of the unsprung mass (Fig 4.8)", lambda r: r.axle_roll),
        (r"$a_y$ [m/s$^2$]", "Lateral acceleration (Fig 4.1)", lambda r: r.lateral)],
    "lane_change": [
        (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.9)", lambda r: r.roll),
        (r"$\dot{\theta}_s$ [rad/s]", "Roll velocity of the sprung mass (Fig 4.10)", lambda r: r.qd[:, 1]),
        (r"$\theta_u$ [rad]", "Roll angle of the unsprung mass (Fig 4.11)", lambda r: r.axle_roll),
        (r"$a_y$ [m/s$^2$]", "Lateral acceleration (model of Fig 4.2)", lambda r: r.lateral)],
    "in_phase_bump": [
        (r"$x_s$ [m]", "Displacement of the sprung mass (Fig 4.12)", lambda r: r.bounce),
        (r"$\ddot{x}_s$ [m/s$^2$]", "Vertical acceleration of the sprung mass (Fig 4.13)", lambda r: r.qdd[:, 0])],
    "out_of_phase_bump": [
        (r"$\theta_s$ [rad]", "Roll angle of the sprung mass (Fig 4.14)", lambda r: r.roll),
        (r"$\ddot{\theta}_s$ [rad/s$^2$]", "Roll acceleration of the sprung mass (Fig 4.15)", lambda r: r.qdd[:, 1]),
        (r"$p_2$ left [kPa abs]", "Chamber II pressure, left strut", lambda r: r.p2[:, 0] / 1e3, 1e3)],
    "right_wheel_step": [
        (r"$\ddot{x}_s$ [m/s$^2$]", "Vertical acceleration of the sprung mass (Fig 4.16)", lambda r: r.qdd[:, 0]),
        (r"$\ddot{\theta}_s$ [rad/s$^2$]", "Roll acceleration of the sprung mass (Fig 4.17)", lambda r: r.qdd[:, 1])],
}
#: One column of a printed table: (summary key, header, unit, format spec).
Column = Tuple[str, str, str, str]
COLUMNS: Dict[str, list[Column]] = {
    "steady_turn": [("final_roll", "steady roll", "rad", ".4f"), ("peak_roll", "peak roll", "rad", ".4f"),
                    ("roll_frequency", "roll osc.", "Hz", ".3f"), ("peak_roll_rate", "peak roll rate", "rad/s", ".4f"),
                    ("peak_axle_roll", "peak axle roll", "rad", ".5f")],
    "lane_change": [("peak_roll", "peak roll", "rad", ".4f"), ("peak_roll_rate", "peak roll rate", "rad/s", ".4f"),
                    ("peak_axle_roll", "peak axle roll", "rad", ".5f")],
    "in_phase_bump": [("peak_bounce", "peak bounce", "m", ".4f"),
                      ("peak_vertical_acceleration", "peak vert acc", "m/s^2", ".3f"),
                      ("peak_pressure", "peak strut p", "Pa abs", ".4g")],
    "out_of_phase_bump": [("peak_roll", "peak roll", "rad", ".4f"),
                          ("peak_roll_acceleration", "peak roll acc", "rad/s^2", ".3f"),
                          ("peak_vertical_acceleration", "peak vert acc", "m/s^2", ".3f"),
                          ("peak_pressure", "peak strut p", "Pa abs", ".4g"),
                          ("min_pressure", "min strut p", "Pa abs", ".4g")],
    "right_wheel_step": [("peak_vertical_acceleration", "peak vert acc", "m/s^2", ".3f"),
                         ("peak_roll_acceleration", "peak roll acc", "rad/s^2", ".3f"),
                         ("peak_roll", "peak roll", "rad", ".4f")],
}
TITLES = {
    "steady_turn": "Steady turn, rounded step to 2.5 m/s² (Figs 4.6-4.8)",
    "lane_change": "Lane change, 0.3 g at 0.3 Hz (Figs 4.9-4.11)",
    "in_phase_bump": "In-phase half-sine bump, 0.05 m over 0.2 s (Figs 4.12, 4.13)",
    "out_of_phase_bump": "Out-of-phase half-sine bump, ±0.05 m over 0.2 s (Figs 4.14, 4.15)",
    "right_wheel_step": "Rounded step of 0.05 m under the right tyre (Figs 4.16, 4.17)",
}


def inputs(study: str,
           **overrides: float) -> Tuple[Optional[excitation.RoadInput], Optional[excitation.AccelerationInput]]:
    """(road, lateral) of a study, defaults overridden by keyword."""
    p = {**INPUTS[study], **overrides}
    if study == "steady_turn":
        return None, excitation.rounded_step_acceleration(**p)
    if study == "lane_change":
        return None, excitation.lane_change(**p)
    if study == "in_phase_bump":
        return excitation.half_sine(wheels="both", **p), None
    if study == "out_of_phase_bump":
        return excitation.half_sine(wheels="out-of-phase", **p), None
    if study == "right_wheel_step":
        return excitation.rounded_step(wheels="right", **p), None
    raise ValueError(f"study: expected one of {', '.join(INPUTS)}, got {study!r}")


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def run(study: str, presets: Optional[Iterable[str]] = None, t_end: Optional[float] = None, dt: float = 2e-3,
        configs: Optional[Dict[str, Config]] = None, **overrides: float) -> Dict[str, Result]:
    """Run a study on the named presets (default: all five) or on given configs."""
    road, lateral = inputs(study, **overrides)
    cfgs = configs or {name: preset(name) for name in (presets or PRESETS)}
    return {name: simulate(cfg, road=road, lateral=lateral, t_end=t_end or DURATION[study], dt=dt,
                           method=METHODS["incompressible"])
            for name, cfg in cfgs.items()}


# -- metrics -----------------------------------------------------------------------------------

def peak(y: npt.ArrayLike) -> float:
    """The largest magnitude of the samples."""
    return float(np.max(np.abs(y)))


def oscillation_frequency(t: npt.ArrayLike, rate: npt.ArrayLike, half_periods: int = 4, after: float = 0.0) -> float:
    """Frequency [Hz] of an oscillation from the zero crossings of its rate (the extrema of
    the signal, whatever it settles to): 1 / (2 x the mean of the first ``half_periods``
    half periods). Crossings of a rate below 2 % of its peak are ripple and ignored. NaN
    with fewer than two crossings (an overdamped response). ``after``: ignore earlier times
    (e.g. while an input still acts)."""
    times, v = np.asarray(t, float), np.asarray(rate, float)
    times, v = times[times >= after], v[times >= after]
    big = np.abs(v) >= 0.02 * np.abs(v).max()
    sign = np.sign(v[big])
    tb = times[big]
    flips = np.flatnonzero(sign[1:] != sign[:-1])
    if flips.size < 2:
        return float("nan")
    crossings = 0.5 * (tb[flips] + tb[flips + 1])
    return float(1.0 / (2.0 * np.diff(crossings[: half_periods + 1]).mean()))


def free_oscillation_frequency(t: npt.ArrayLike, y: npt.ArrayLike, rate: npt.ArrayLike,
                               fraction: float = 0.2) -> float:
    """Frequency [Hz] of the free oscillation once it has decayed: from the time after which
    |y| stays below ``fraction`` of its peak (quadratic orifice damping stiffens a strut at
    high velocity, so the first swings after a shock are faster than the free oscillation)."""
    times, values = np.asarray(t, float), np.asarray(y, float)
    above = np.flatnonzero(np.abs(values) > fraction * np.abs(values).max())
    start = float(times[above[-1]] if above.size else times[0])
    return oscillation_frequency(times, rate, after=start)


def summary(results: Dict[str, Result]) -> Dict[str, Dict[str, float]]:
    """Key numbers of each run: peaks of roll angle, roll rate, roll and vertical
    acceleration, axle roll, the final roll angle and the roll oscillation frequency."""
    out: Dict[str, Dict[str, float]] = {}
    for name, r in results.items():
        out[name] = {
            "peak_roll": peak(r.roll),
            "peak_roll_rate": peak(r.qd[:, 1]),
            "peak_roll_acceleration": peak(r.qdd[:, 1]),
            "peak_bounce": peak(r.bounce),
            "peak_vertical_acceleration": peak(r.qdd[:, 0]),
            "peak_axle_roll": peak(r.axle_roll),
            "final_roll": float(r.roll[-1]),
            "final_axle_roll": float(r.axle_roll[-1]),
            "roll_frequency": oscillation_frequency(r.t, r.qd[:, 1]),
            "peak_pressure": float(max(r.p1.max(), r.p2.max(), r.p3.max())),
            "min_pressure": float(min(r.p1.min(), r.p2.min())),
        }
    return out


def print_table(title: str, rows: Dict[str, Dict[str, float]], columns: Sequence[Column]) -> None:
    """columns: (key, header, unit, format)."""
    print(title)
    print(f"{'suspension':<32}" + "".join(f" {h:>14}" for _, h, _, _ in columns))
    print(f"{'':<32}" + "".join(f" {'[' + u + ']':>14}" for _, _, u, _ in columns))
    for name, row in rows.items():
        print(f"{DISPLAY_NAMES.get(name, name):<32}" + "".join(f" {format(row[k], fmt):>14}" for k, _, _, fmt in columns))


def print_configs(runs: Iterable[Union[Config, FullVehicle, Result, FullResult]]) -> None:
    """What was run, where it differs from its preset: one line per configuration (a Config,
    a FullVehicle or the result of either), duplicates once. "ran IC-3 fixed: preset IC-3
    with orifice_area = 0.0002 m^2 (preset: 0.0003)"."""
    seen = set()
    for run in runs:
        item: Union[Config, FullVehicle]
        if isinstance(run, Result):  # a result: what it ran
            item = run.config
        elif isinstance(run, FullResult):
            item = run.vehicle
        else:
            item = run
        if isinstance(item, FullVehicle):
            extra = [f"{k} = {'(changed)' if k == 'axles' else repr(v)}" for k, (v, _) in item.changes().items()]
            line = (f"{item.label} on two axles from {item.origin}" if item.origin else f"{item.label} (its own axles)") + (
                f", with {', '.join(extra)}" if extra else "")
        else:
            line = item.describe_changes()
        if line not in seen:
            seen.add(line)
            print(f"ran {line}")


# -- the scenario scripts' common body -------------------------------------------------------------

def scenario_main(study: str, argv: Optional[Sequence[str]], *, description: str,
                  out_dir: str | os.PathLike[str],
                  extra: Optional[Callable[[Sequence[str]], Dict[str, Config]]] = None) -> Dict[str, Result]:
    """Parse --preset/--save/--png/--t-end/--dt, run the study, print the table, write the
    Rerun recording and the figure (atomically), and return the results. ``extra``: a
    function of the chosen presets giving more configs to run beside them (label -> Config)."""
    import argparse
    from pathlib import Path

    from ..output import plotting, recording

    ap = argparse.ArgumentParser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--preset", action="append", choices=PRESETS, help="suspension to run (repeatable; default: all five)")
    ap.add_argument("--save", type=Path, default=Path(out_dir) / f"{study}.rrd", help="Rerun recording to write")
    ap.add_argument("--png", type=Path, default=None, help="figure to write (default: beside the recording)")
    ap.add_argument("--t-end", type=float, default=DURATION[study], help=f"simulated time [s] (default {DURATION[study]:g})")
    ap.add_argument("--dt", type=float, default=2e-3, help="output step [s] (default 0.002)")
    args = ap.parse_args(argv)
    results = run(study, args.preset, t_end=args.t_end, dt=args.dt)
    more = extra(list(args.preset or PRESETS)) if extra is not None else {}
    if more:
        results.update(run(study, t_end=args.t_end, dt=args.dt, configs=more))
    title = TITLES[study]
    print_configs(results.values())
    print_table(title, summary(results), COLUMNS[study])
    for name, r in results.items():  # the runs collect their findings (the thesis' reading): said here
        for f in r.warnings:
            print(f"note: {DISPLAY_NAMES.get(name, name)}: {f.condition} from t = {f.first_time:.3g} s for "
                  f"{f.duration:.3g} s: {f.message}; {f.advice}")
    rrd = recording.record_runs(args.save, results, f"hydrolink_{study}")
    png = plotting.save(plotting.time_histories(results, PANELS[study], title), args.png or args.save.with_suffix(".png"))
    print(f"wrote {rrd} ({rrd.stat().st_size / 1e6:.1f} MB) and {png}")
    return results


# -- frequency response (Sec. 4.5) -----------------------------------------------------------------

#: The sweep grid of Figs 4.18-4.21: 0.2-12 Hz, denser around the body modes.
SWEEP_FREQUENCIES = np.unique(np.concatenate([np.linspace(0.2, 2.0, 37), np.linspace(2.0, 12.0, 41)]))


def sweep_configs(presets: Optional[Iterable[str]] = None, gravity_roll_moment: bool = True) -> Dict[str, Config]:
    """The configurations :func:`transmissibility_sweeps` runs: the presets, with or without
    the gravity roll moment."""
    return {name: preset(name).replace(gravity_roll_moment=gravity_roll_moment) for name in presets or PRESETS}


def transmissibility_sweeps(presets: Optional[Iterable[str]] = None, freqs: Optional[npt.ArrayLike] = None,
                            modes: Sequence[str] = ("bounce", "roll"), gravity_roll_moment: bool = True,
                            amplitude: float = 0.01,
                            progress: Optional[bool] = None) -> Dict[Tuple[str, str], Transmissibility]:
    """(preset, mode) -> Transmissibility for the 0.01 m harmonic inputs of Sec. 4.5."""
    from ..analysis.frequency_response import transmissibility

    grid = SWEEP_FREQUENCIES if freqs is None else freqs
    out: Dict[Tuple[str, str], Transmissibility] = {}
    for name, cfg in sweep_configs(presets, gravity_roll_moment).items():
        for mode in modes:
            out[(name, mode)] = transmissibility(cfg, grid, mode, amplitude, progress=progress, label=name,
                                                 method=METHODS["incompressible"], **SWEEP_SETTINGS)
    return out


# -- static characteristics (Sec. 3.7) -----------------------------------------------------------

DEFLECTION = np.linspace(-0.03, 0.03, 61)  #: m, Fig 3.5's +-0.03 m
ROLL = np.linspace(0.0, 0.1, 51)  #: rad, Fig 3.6
VELOCITY = np.linspace(0.0, 0.5, 51)  #: m/s, Figs 3.7, 3.8


class StaticCurves(TypedDict):
    """One suspension's curves of Figs 3.5-3.8 on DEFLECTION, ROLL and VELOCITY."""

    rate: FloatArray  #: N/m, bounce suspension rate against DEFLECTION
    roll: FloatArray  #: N m/rad, roll stiffness against ROLL
    bounce_damping: FloatArray  #: N, damping force against VELOCITY, bounce
    roll_damping: FloatArray  #: N, the same, roll


def static_curves(names: Optional[Iterable[str]] = None) -> Dict[str, StaticCurves]:
    """Figs 3.5-3.8: rate vs deflection, roll stiffness vs roll, damping vs velocity."""
    from ..analysis.static import damping_force_curve, roll_stiffness_curve, suspension_rate_curve

    out: Dict[str, StaticCurves] = {}
    for name in names or PRESETS:
        cfg = preset(name)
        out[name] = {
            "rate": suspension_rate_curve(cfg, DEFLECTION),
            "roll": roll_stiffness_curve(cfg, ROLL)[0],
            "bounce_damping": damping_force_curve(cfg, VELOCITY, "bounce"),
            "roll_damping": damping_force_curve(cfg, VELOCITY, "roll"),
        }
    return out
