"""Harsh events beyond the thesis' small motions (issue 15, part 5): a kerb strike, a deep
pothole and a washboard road at speed, for IC-3 and the unconnected bus at both fidelities,
with tyre lift-off and the struts' end stops (the presets' defaults). Used by
scenarios/harsh_events.py.

The road is a point contact under each tyre (the thesis' tyre, now unable to pull): it
follows the kerb and the pothole's profile exactly where the tyre touches, and a wheel that
leaves the road flies until it lands.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Dict, List, Mapping, Sequence, Tuple, TypedDict

import numpy as np
from matplotlib.figure import Figure

from .. import excitation
from ..config import Config, preset
from ..output.plotting import pyplot
from ..output.recording import colour
from ..simulation import Result, simulate
from ..validity import collecting

#: The presets of the study and the fidelities each runs at.
PRESETS = ("IC-3", "unconnected")
FIDELITIES = ("incompressible", "compressible")
SIDES = ("left", "right")


@dataclass(frozen=True)
class Event:
    """One harsh event: its road input, a one-line description and the run's length."""

    name: str  #: short id (a Rerun path segment)
    description: str  #: what the road does, with its numbers
    road: excitation.RoadInput
    t_end: float  #: s


def events(speed: float = 10.0, kerb_height: float = 0.15, pothole_depth: float = 0.3,
           pothole_length: float = 1.0, washboard_amplitude: float = 0.02, washboard_wavelength: float = 1.4,
           t_end: float = 2.0) -> List[Event]:
    """The three events at ``speed`` [m/s]: a kerb strike (a ``kerb_height`` step under the
    right tyre, rising as a 0.5 m tyre meets it: 90 % in 0.5 m / speed), a pothole under the
    left tyre (a half-sine ``pothole_depth`` deep and ``pothole_length`` long) and a
    washboard road (corrugations across the road, both tyres in phase, ``washboard_amplitude``
    at ``washboard_wavelength``: speed / wavelength Hz)."""
    rise = 0.5 / speed  # s, 90 % of the kerb: the contact patch's 0.5 m at speed
    rate = 3.89 / rise  # 1 - (1 + x) e^-x = 0.9 at x = 3.89
    freq = speed / washboard_wavelength
    return [
        Event("kerb", f"{kerb_height:g} m kerb under the right tyre at {speed:g} m/s (90 % in {rise * 1e3:.0f} ms)",
              excitation.rounded_step(kerb_height, rate, 0.1, "right"), t_end),
        Event("pothole", f"{pothole_depth:g} m deep, {pothole_length:g} m long pothole under the left tyre at "
              f"{speed:g} m/s ({pothole_length / speed * 1e3:.0f} ms)",
              excitation.half_sine(-pothole_depth, pothole_length / speed, 0.1, "left"), t_end),
        Event("washboard", f"washboard ±{washboard_amplitude:g} m, {washboard_wavelength:g} m wavelength at "
              f"{speed:g} m/s ({freq:.3g} Hz, both tyres)",
              excitation.harmonic(washboard_amplitude, freq, "both", 0.1), t_end),
    ]


@collecting()  # harsh on purpose: the table reports the findings (res.warnings) instead
def run(configs: Sequence[Config], evs: Sequence[Event], dt: float = 1e-3,
        fidelities: Sequence[str] = FIDELITIES) -> Dict[str, Result]:
    """label -> result for every event, configuration and fidelity (labels without spaces:
    "kerb/IC-3/compressible"). A run the solver cannot finish returns its samples up to the
    failure (``res.complete`` False, ``res.error`` the cause)."""
    out: Dict[str, Result] = {}
    for ev in evs:
        for cfg in configs:
            for fid in fidelities:
                out[f"{ev.name}/{cfg.name}/{fid}"] = simulate(cfg, road=ev.road, t_end=ev.t_end, dt=dt, fidelity=fid,
                                                              on_error="partial")
    return out


def default_configs(names: Sequence[str] = PRESETS) -> List[Config]:
    """The presets as the user gets them (tyre lift-off and end stops on)."""
    return [preset(n) for n in names]


class Row(TypedDict):
    """One run's numbers."""

    label: str
    complete: bool
    peak_roll: float  #: rad, max |theta_s|
    peak_bounce: float  #: m, max |x_s|
    max_tyre_load: float  #: N, the largest total tyre force (static + increment)
    min_tyre_load: float  #: N, the smallest (0 when a wheel left the road)
    time_off_ground: float  #: s, the longest time any tyre was off the road (summed samples)
    time_on_stops: float  #: s, samples with any end stop in contact, times dt
    peak_stop_force: float  #: N, max |stop force| of a station (all its struts)
    strut_travel: Tuple[float, float]  #: m, the most compressed and most extended strut deflection
    cavitating: float  #: s, samples with a chamber below the vapour pressure, times dt
    min_pressure: float  #: Pa abs, the lowest chamber pressure (I or II)
    steps: int


def numbers(label: str, res: Result) -> Row:
    """The study's numbers of one run."""
    dt = float(res.t[1] - res.t[0]) if len(res.t) > 1 else 0.0
    load = res.tyre_force + np.asarray(res.config.model.equilibrium.tyre_load)[None, :]
    off = ~np.asarray(res.in_contact, bool)
    stop = np.asarray(res.stop_force)
    return Row(label=label, complete=bool(res.complete), peak_roll=float(np.abs(res.roll).max()),
               peak_bounce=float(np.abs(res.bounce).max()), max_tyre_load=float(load.max()),
               min_tyre_load=float(max(load.min(), 0.0)), time_off_ground=float(off.sum(axis=0).max() * dt),
               time_on_stops=float((stop != 0.0).any(axis=1).sum() * dt),
               peak_stop_force=float(np.abs(stop).max()) if stop.size else 0.0,
               strut_travel=(float(res.z.min()), float(res.z.max())),
               cavitating=float(np.asarray(res.cavitating).any(axis=1).sum() * dt),
               min_pressure=float(min(res.p1.min(), res.p2.min())), steps=int(res.stats["steps"]))


def table(runs: Mapping[str, Result]) -> List[Row]:
    """:func:`numbers` of every run."""
    return [numbers(label, res) for label, res in runs.items()]


def format_table(rows: Sequence[Row]) -> str:
    """The rows as a fixed-width text table."""
    head = (f"{'run':34} {'roll [rad]':>10} {'bounce [m]':>10} {'max tyre [kN]':>13} {'off ground [s]':>14} "
            f"{'on stops [s]':>12} {'stop [kN]':>9} {'travel [mm]':>15} {'cavit. [s]':>10} {'min p [kPa]':>11}")
    lines = [head]
    for r in rows:
        lo, hi = r["strut_travel"]
        lines.append(f"{r['label'] + ('' if r['complete'] else ' (stopped)'):34} {r['peak_roll']:10.4f} "
                     f"{r['peak_bounce']:10.4f} {r['max_tyre_load'] / 1e3:13.0f} {r['time_off_ground']:14.3f} "
                     f"{r['time_on_stops']:12.3f} {r['peak_stop_force'] / 1e3:9.0f} "
                     f"{lo * 1e3:7.0f}/{hi * 1e3:<7.0f} {r['cavitating']:10.3f} {r['min_pressure'] / 1e3:11.0f}")
    return "\n".join(lines)


def figure(runs: Mapping[str, Result], evs: Sequence[Event], title: str = "Harsh events") -> Figure:
    """One column per event: the total tyre load of each run on the struck side (0: off the
    ground), its strut deflection with the stops' travel, the sprung roll (bounce on the
    washboard) and the strut's lowest chamber pressure with the vapour pressure."""
    plt = pyplot
    fig, ax = plt.subplots(4, len(evs), figsize=(5.2 * len(evs), 13), squeeze=False)
    for col, ev in enumerate(evs):
        mine = {k: r for k, r in runs.items() if k.split("/")[0] == ev.name}
        names = list(dict.fromkeys(k.split("/")[1] for k in mine))  # one colour per suspension
        for label, res in mine.items():
            c = np.asarray(colour(res.config.name, names.index(label.split("/")[1])), float) / 255.0
            run_label = label.split("/", 1)[1]
            ls = "-" if res.fidelity == "incompressible" else "--"
            load = res.tyre_force + np.asarray(res.config.model.equilibrium.tyre_load)[None, :]
            s = 0 if ev.name == "pothole" else 1  # the struck side (both alike on the washboard)
            ax[0, col].plot(res.t, load[:, s] / 1e3, color=c, ls=ls, lw=1.1, label=run_label)
            ax[1, col].plot(res.t, res.z[:, s] * 1e3, color=c, ls=ls, lw=1.1, label=run_label)
            ax[2, col].plot(res.t, res.bounce if ev.name == "washboard" else res.roll, color=c, ls=ls, lw=1.1,
                            label=run_label)
            # the lowest of the strut's chambers (chamber I is vented, at p_a, on an unconnected strut)
            low = np.minimum(res.p1[:, s], res.p2[:, s]) if res.config.side("rod_side_area")[s] > 0 else res.p2[:, s]
            ax[3, col].plot(res.t, low / 1e3, color=c, ls=ls, lw=1.1, label=run_label)
        side = "left" if ev.name == "pothole" else "right"
        ax[0, col].set(title=ev.description, xlabel="Time [s]", ylabel=f"{side} tyre load [kN] (0: off the road)")
        ax[0, col].title.set_fontsize(8)
        cfg0 = next(iter(mine.values())).config if mine else None
        if cfg0 is not None:  # the stops are at the static position's deflection +- their travel
            bump, rebound = cfg0.side("bump_travel")[0], cfg0.side("rebound_travel")[0]
            ax[1, col].axhline(-bump * 1e3, color="k", lw=0.8, ls=":")
            ax[1, col].axhline(rebound * 1e3, color="k", lw=0.8, ls=":")
            ax[1, col].set_title(f"dotted: the stops' travel from rest, -{bump * 1e3:.0f} / +{rebound * 1e3:.0f} mm",
                                 fontsize=8)
        ax[1, col].set(xlabel="Time [s]", ylabel=f"{side} strut deflection [mm] (+ extension)")
        ax[2, col].set(xlabel="Time [s]", ylabel="sprung bounce x_s [m]" if ev.name == "washboard"
                       else "sprung roll θ_s [rad]")
        vapour = cfg0.compressible.vapour_pressure if cfg0 is not None else 0.0
        ax[3, col].axhline(vapour / 1e3, color="r", lw=0.8, ls=":")
        ax[3, col].set(title=f"red dotted: vapour pressure {vapour / 1e3:g} kPa (below: unphysical)",
                       xlabel="Time [s]", ylabel=f"{side} strut, lowest chamber [kPa abs]")
        ax[3, col].title.set_fontsize(8)
    for a in ax.flat:
        if a.lines:
            a.grid(True, alpha=0.3)
    ax[0, 0].legend(fontsize=7, title="solid: incompressible, dashed: compressible", title_fontsize=7)
    fig.suptitle(title)
    fig.tight_layout()
    return fig
