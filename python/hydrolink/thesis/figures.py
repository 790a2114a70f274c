"""The thesis' figures (and those of the studies beyond it), named after them; the generic
helpers (pyplot, time_histories, save) are hydrolink.output.plotting."""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING, Dict, List, Literal, Optional, Tuple, Union

import numpy as np
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from .._typing import FloatArray
from ..config import DISPLAY_NAMES
from ..output.plotting import pyplot
from ..output.recording import colour
from ..simulation import Result

if TYPE_CHECKING:
    from ..analysis.frequency_response import Transmissibility
    from ..analysis.metrics import Spectrum
    from ..analysis.static import DamperCharacteristic
    from ..full_vehicle import FullResult
    from .studies import StaticCurves

#: One panel of a 2 x 2 sweep figure: (mode, "sprung" or "unsprung", y label, title).
SweepPanel = Tuple[str, str, str, str]
#: A line's colour: an RGB triple in [0, 1] (None: matplotlib's next).
Colour = Union[Tuple[float, float, float], FloatArray, None]


def _rgb(label: str, i: int) -> FloatArray:
    """The recording's colour of ``label`` as matplotlib wants it (floats in [0, 1])."""
    return np.array(colour(label, i), float) / 255.0


def _sweep_panels(sweeps: Mapping[Tuple[str, str], Transmissibility], title: str, panels: Sequence[SweepPanel],
                  style: Callable[[str, int], Tuple[str, Colour]]) -> Figure:
    """2 x 2 transmissibility panels (mode, curve, y label, title); style(key, i) gives the
    line's (label, colour) for a sweep key (name, mode)."""
    plt = pyplot
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    for ax, (mode, which, ylabel, panel) in zip(axes.flat, panels):
        for i, ((name, m), tr) in enumerate((k, v) for k, v in sweeps.items() if k[1] == mode):
            label, col = style(name, i)
            ax.plot(tr.freq, tr.sprung if which == "sprung" else tr.unsprung, color=col, label=label, lw=1.4)
        ax.set_xlabel("Frequency [Hz]")
        ax.set_ylabel(ylabel)
        ax.set_title(panel, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def transmissibility_figure(sweeps: Mapping[Tuple[str, str], Transmissibility], title: str) -> Figure:
    """Figs 4.18-4.21 from {(preset, mode): Transmissibility}."""
    panels = [("bounce", "sprung", r"$T_{xs} = X_s/X_e$", "Fig 4.18: sprung mass, in-phase input"),
              ("bounce", "unsprung", r"$T_{xu} = X_u/X_e$", "Fig 4.19: unsprung mass, in-phase input"),
              ("roll", "sprung", r"$T_{\theta s} = \Theta_s/\Theta_e$", "Fig 4.20: sprung mass, out-of-phase input"),
              ("roll", "unsprung", r"$T_{\theta u} = \Theta_u/\Theta_e$", "Fig 4.21: unsprung mass, out-of-phase input")]
    return _sweep_panels(sweeps, title, panels,
                         lambda name, i: (DISPLAY_NAMES.get(name, name), _rgb(name, i)))


def static_properties_figure(data: Mapping[str, StaticCurves]) -> Figure:
    """Figs 3.5-3.8 from hydrolink.thesis.studies.static_curves()."""
    from .studies import DEFLECTION, ROLL, VELOCITY

    plt = pyplot
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    spec: List[Tuple[Literal["rate", "roll", "bounce_damping", "roll_damping"], FloatArray, float, str, str, str]] = [
            ("rate", DEFLECTION * 1e3, 1e-3, "Strut deflection z [mm] (extension > 0)", "Suspension rate [kN/m]",
             "Fig 3.5: suspension rate"),
            ("roll", ROLL, 1e-3, "Relative roll angle [rad]", "Roll stiffness [kN m/rad]", "Fig 3.6: roll stiffness"),
            ("bounce_damping", VELOCITY, 1e-3, "Strut velocity [m/s]", "Damping force [kN]",
             "Fig 3.7: one strut, bounce mode"),
            ("roll_damping", VELOCITY, 1e-3, "Strut velocity [m/s]", "Damping force [kN]",
             "Fig 3.8: one strut, roll mode")]
    for ax, (key, x, s, xl, yl, title) in zip(axes.flat, spec):
        for i, (name, d) in enumerate(data.items()):
            ax.plot(x, d[key] * s, color=_rgb(name, i), lw=1.4, label=DISPLAY_NAMES.get(name, name))
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Static properties of the hydro-pneumatic suspensions (Table 3.2 designs)")
    fig.tight_layout()
    return fig


# -- Chapter 5 ---------------------------------------------------------------------------------

_KIND_COLOUR: Dict[str, Tuple[float, float, float]] = {"fixed": (31 / 255, 119 / 255, 180 / 255), "multistage": (214 / 255, 39 / 255, 40 / 255)}


def damper_characteristics_figure(chars: Mapping[Union[str, float], DamperCharacteristic],
                                  strut_velocity: Optional[Tuple[FloatArray, FloatArray]] = None,
                                  lateral: Optional[Tuple[FloatArray, FloatArray]] = None) -> Figure:
    """Figs 5.1-5.3, 5.5-5.8 from hydrolink.thesis.chapter5: characteristics {delta or "fixed": ...},
    strut_velocity (freqs, amplitude) and lateral (a_y, peak strut velocity)."""
    plt = pyplot
    fig, axes = plt.subplots(2, 3, figsize=(14, 7.5))
    for key, c in chars.items():
        label = "fixed orifice $a_1$" if key == "fixed" else rf"multi-stage, $\delta$ = {key:g}"
        style: Dict[str, str] = dict(ls="--", color="k") if key == "fixed" else {}
        axes[0, 0].plot(c.velocity, c.force / 1e3, label=label, **style)
        axes[0, 1].plot(c.velocity, c.alpha, label=label, **style)
        axes[0, 2].plot(c.velocity, c.area * 1e4, label=label, **style)
        axes[1, 0].plot(c.velocity, c.pressure / 1e3, label=label, **style)
    titles = [("Figs 5.1, 5.3: damping force (one strut, roll mode)", "Damping force [kN]"),
              (r"Fig 5.2: damping parameter $\alpha = f/(c_c \dot z)$", r"$\alpha$ [-]"),
              ("Fig 5.5: orifice area", r"Orifice area [10$^{-4}$ m$^2$]"),
              ("Fig 5.6: pressure differential", r"$|p_{23}|$ [kPa]")]
    for ax, (title, ylabel) in zip([axes[0, 0], axes[0, 1], axes[0, 2], axes[1, 0]], titles):
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("Strut velocity [m/s]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    if strut_velocity is not None:
        f, a = strut_velocity
        axes[1, 1].plot(f, a, "o-", ms=3)
        for level in (0.09, 0.28):
            axes[1, 1].axhline(level, color="grey", lw=0.8, ls=":")
        axes[1, 1].set_title("Fig 5.7: strut velocity, 0.01 m out-of-phase input", fontsize=10)
        axes[1, 1].set_xlabel("Frequency [Hz]")
        axes[1, 1].set_ylabel("Strut velocity amplitude [m/s]")
        axes[1, 1].grid(True, alpha=0.3)
    if lateral is not None:
        a, v = lateral
        axes[1, 2].plot(a, v, "o-", ms=3)
        axes[1, 2].axhline(0.09, color="grey", lw=0.8, ls=":")
        axes[1, 2].set_title("Fig 5.8: peak strut velocity, rounded-step lateral", fontsize=10)
        axes[1, 2].set_xlabel(r"Final lateral acceleration [m/s$^2$]")
        axes[1, 2].set_ylabel("Peak strut velocity [m/s]")
        axes[1, 2].grid(True, alpha=0.3)
    fig.suptitle("The multi-stage damper of Sec. 5.2 on IC-3")
    fig.tight_layout()
    return fig


def damper_sweeps_figure(sweeps: Mapping[Tuple[str, str], Transmissibility], title: str) -> Figure:
    """Figs 5.16-5.19 from {(kind, mode): Transmissibility}."""
    panels = [("bounce", "sprung", r"$T_{xs}$", "Fig 5.16: sprung mass, in-phase"),
              ("bounce", "unsprung", r"$T_{xu}$", "Fig 5.17: unsprung mass, in-phase"),
              ("roll", "sprung", r"$T_{\theta s}$", "Fig 5.18: sprung mass, out-of-phase"),
              ("roll", "unsprung", r"$T_{\theta u}$", "Fig 5.19: unsprung mass, out-of-phase")]
    return _sweep_panels(sweeps, title, panels, lambda kind, i: (kind, _KIND_COLOUR.get(kind)))


#: The metrics random_road_figure shows: (key of hydrolink.analysis.metrics.ride_metrics,
#: title, unit, factor to that unit).
RIDE_BARS = (("weighted_rms_vertical", "Comfort: a_wz (Wk)", "m/s²", 1.0),
             ("weighted_rms_roll", "Comfort: roll a_wroll (We)", "rad/s²", 1.0),
             ("rms_dynamic_tyre_load", "Road holding: RMS dynamic tyre load", "/ static", 1.0),
             ("rms_working_space", "Working space, RMS", "mm", 1e3))


def random_road_figure(road_curves: Tuple[FloatArray, FloatArray, FloatArray, FloatArray],
                       psds: Mapping[str, Spectrum], title: str,
                       table: Optional[Mapping[str, Mapping[str, float]]] = None,
                       identical_tracks: bool = False) -> Figure:
    """Figs 5.20, 5.24-5.26: road PSD (eq 5.7 vs the generated profile's Welch estimate)
    and sprung acceleration PSDs; with ``table`` ({label: ride_metrics}) the comfort,
    road-holding and working-space metrics the scenario compares, one bar per run (the roll
    metric "n/a" for identical tracks: the road excites no roll). road_curves: (f, target
    G, welch f, welch G); psds: {label: (f, G)}."""
    plt = pyplot
    bars: List[Axes] = []
    if table:
        fig = plt.figure(figsize=(13, 8.2))
        grid = fig.add_gridspec(2, len(RIDE_BARS), height_ratios=[1.25, 1])
        axes = np.array([fig.add_subplot(grid[0, :2]), fig.add_subplot(grid[0, 2:])])
        bars = [fig.add_subplot(grid[1, i]) for i in range(len(RIDE_BARS))]
    else:
        fig, axes = plt.subplots(1, 2, figsize=(12, 4.5))
    f, target, fw, gw = road_curves
    axes[0].loglog(fw, gw, lw=0.8, label="generated profile (Welch)")
    axes[0].loglog(f, target, "k--", lw=1.4, label="eq (5.7)")
    # Fitted to the road's own band: the filtered profile's estimate falls by decades above it.
    axes[0].set_ylim(float(np.min(target)) / 30.0, float(np.max(target)) * 10.0)
    axes[0].set_xlim(0.1, 30)
    # The y range of the plotted band: the Welch estimate runs to the Nyquist frequency,
    # where it falls by 20 decades and would squash the band the figure is about.
    shown = (np.asarray(f) >= 0.1) & (np.asarray(f) <= 30)
    axes[0].set_ylim(np.min(np.asarray(target)[shown]) / 100, np.max(np.asarray(target)[shown]) * 100)
    axes[0].set_xlabel("Frequency [Hz]")
    axes[0].set_ylabel(r"Road PSD [m$^2$/Hz], one-sided")
    axes[0].set_title("Fig 5.24: road PSD at the vehicle's speed", fontsize=10)
    axes[0].legend(fontsize=8)
    axes[0].grid(True, which="both", alpha=0.3)
    for label, (fq, g) in psds.items():
        axes[1].plot(fq, g, lw=1.2, label=label)
    axes[1].set_xlim(0, 20)
    axes[1].set_xlabel("Frequency [Hz]")
    axes[1].set_ylabel(r"Vertical acceleration PSD [(m/s$^2$)$^2$/Hz]")
    axes[1].set_title("Figs 5.25, 5.26: sprung-mass vertical acceleration", fontsize=10)
    axes[1].legend(fontsize=8)
    axes[1].grid(True, alpha=0.3)
    rows = table or {}
    labels = list(rows)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, (key, name, unit, factor) in zip(bars, RIDE_BARS):
        ax.set_title(f"{name} [{unit}]", fontsize=9)
        ax.set_xticks(range(len(labels)), labels, rotation=30, ha="right", fontsize=8)
        if key == "weighted_rms_roll" and identical_tracks:
            ax.text(0.5, 0.5, "n/a: identical tracks\n(the road excites no roll)", ha="center", va="center",
                    transform=ax.transAxes, fontsize=9)
            ax.set_xticks([])
            ax.set_yticks([])
            continue
        values = [factor * rows[lab][key] for lab in labels]
        ax.bar(range(len(labels)), values, color=[colours[i % len(colours)] for i in range(len(labels))])
        for i, v in enumerate(values):
            ax.text(i, v, f"{v:.3g}", ha="center", va="bottom", fontsize=8)
        ax.set_ylim(0, 1.18 * max(values) if max(values) > 0 else 1.0)
        ax.grid(True, axis="y", alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def damper_comparison_figure(step: Mapping[str, Result], harmonic: Mapping[str, Result],
                             lane: Mapping[str, Result]) -> Figure:
    """Figs 5.9-5.14 from hydrolink.thesis.chapter5 runs {kind: Result}."""
    from .chapter5 import LABELS

    plt = pyplot
    fig, axes = plt.subplots(4, 2, figsize=(12, 13))
    panels: List[Tuple[Mapping[str, Result], Callable[[Result], FloatArray], str, str]] = [
              (step, lambda r: r.qd[:, 0], r"$\dot x_s$ [m/s]", "Fig 5.9: vertical velocity, right-wheel step"),
              (step, lambda r: r.qd[:, 1], r"$\dot\theta_s$ [rad/s]", "Fig 5.10: roll velocity, right-wheel step"),
              (step, lambda r: r.qdd[:, 0], r"$\ddot x_s$ [m/s$^2$]", "Fig 5.11: vertical acceleration, right-wheel step"),
              (step, lambda r: r.qdd[:, 1], r"$\ddot\theta_s$ [rad/s$^2$]", "Fig 5.12: roll acceleration, right-wheel step"),
              (lane, lambda r: r.roll, r"$\theta_s$ [rad]", "Fig 5.14: sprung roll, lane change"),
              (lane, lambda r: r.axle_roll, r"$\theta_u$ [rad]", "Fig 5.15: unsprung roll, lane change"),
              (harmonic, lambda r: r.qdd[:, 1], r"$\ddot\theta_s$ [rad/s$^2$]", "Fig 5.13: steady roll acceleration, 6 Hz"),
              (harmonic, lambda r: r.damper_stage[:, 0].astype(float), "stage", "Damper stage, left strut, 6 Hz")]
    for ax, (runs, get, ylabel, title) in zip(axes.flat, panels):
        for kind, r in runs.items():
            t, y = r.t, get(r)
            if runs is harmonic:  # the last three cycles
                sel = t >= t[-1] - 0.5
                t, y = t[sel] - t[sel][0], y[sel]
            ax.plot(t, y, color=_KIND_COLOUR[kind], label=LABELS[kind], lw=1.2)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("Time [s]")
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("IC-3: fixed orifice (a = 2e-4 m²) vs multi-stage damper")
    fig.tight_layout()
    return fig


def fidelity_figure(runs: Mapping[str, Result], conv: Mapping[str, Sequence[Tuple[float, float]]],
                    sweeps: Optional[Mapping[Tuple[str, str, str], Transmissibility]] = None,
                    title: str = "") -> Figure:
    """The two fidelities: roll angle and chamber pressures of one manoeuvre, pipe Reynolds
    number, the convergence of the compressible model to the incompressible one, and (if
    given) their transmissibility."""
    plt = pyplot
    rows = 4 if sweeps else 3
    fig, ax = plt.subplots(rows, 2, figsize=(11, 3.4 * rows), squeeze=False)
    top = [(-np.inf, 0.0, ""), (-np.inf, 0.0, "")]  # each strut's highest pressure: (p, t, run)
    for i, (label, res) in enumerate(runs.items()):
        c = _rgb(label, i)
        ax[0, 0].plot(res.t, res.roll, color=c, lw=1.3, label=label)
        for s, side in enumerate(("left", "right")):  # both struts: the extremes are not on one side
            for pressure, name, ls in ((res.p1, "p1 (chamber I)", "-"), (res.p2, "p2 (chamber II)", "--")):
                ax[1, s].plot(res.t, pressure[:, s] / 1e3, color=c, lw=1.2, ls=ls, label=f"{label}: {name}")
                k = int(np.argmax(pressure[:, s]))
                if pressure[k, s] > top[s][0]:
                    top[s] = (float(pressure[k, s]), float(res.t[k]), label)
        if res.pipe_reynolds.shape[1]:
            ax[0, 1].plot(res.t, res.pipe_reynolds[:, 0], color=c, lw=1.2, label=label)
    ax[0, 0].set(title="Sprung roll", xlabel="Time [s]", ylabel="θ_s [rad]")
    for s, side in enumerate(("Left", "Right")):
        p, t, label = top[s]
        if label:
            ax[1, s].annotate(f"max {p / 1e6:.2f} MPa ({label})", (t, p / 1e3), fontsize=8,
                              xytext=(8, -4), textcoords="offset points")
        ax[1, s].axhline(0.0, color="k", lw=0.8)
        ax[1, s].set(title=f"{side} strut chambers (absolute)", xlabel="Time [s]", ylabel="pressure [kPa]")
    ax[0, 1].set(title="Reynolds number, pipe right I → left II", xlabel="Time [s]", ylabel="Re")
    for name, pts in conv.items():
        f, d = np.array(pts).T
        ax[2, 0].loglog(f, d, "o-", label=name)
    ax[2, 0].set(title="Compressible → incompressible", xlabel="bulk modulus / nominal (inertance × nominal / it)",
                 ylabel="max |Δθ_s| / max |θ_s|")
    _extremes_table(ax[2, 1], runs)
    if sweeps:
        for col, mode in enumerate(("bounce", "roll")):
            for (name, m, fid), tr in sweeps.items():
                if m == mode:
                    ax[3, col].loglog(tr.freq, tr.sprung, ls="-" if fid == "compressible" else "--",
                                      label=f"{name} {fid}")
            ax[3, col].set(title=f"Sprung {mode} transmissibility (no gravity roll moment)", xlabel="Frequency [Hz]",
                           ylabel="T_xs" if mode == "bounce" else "T_θs")
    for a in ax.flat:
        if a.lines:
            a.grid(True, which="both", alpha=0.3)
            a.legend(fontsize=7)
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def strut_extremes(res: Result) -> Dict[str, float]:
    """Lowest and highest chamber pressure [Pa abs] of each strut (chambers I and II)."""
    out: Dict[str, float] = {}
    for s, side in enumerate(("left", "right")):
        out[f"min_{side}"] = float(min(res.p1[:, s].min(), res.p2[:, s].min()))
        out[f"max_{side}"] = float(max(res.p1[:, s].max(), res.p2[:, s].max()))
    return out


def _extremes_table(ax: Axes, runs: Mapping[str, Result]) -> None:
    """The chamber-pressure extremes of every strut as a table in an axes."""
    rows = []
    for label, res in runs.items():
        e = strut_extremes(res)
        rows.append([label] + [f"{e[k] / 1e3:.0f}" for k in ("min_left", "max_left", "min_right", "max_right")])
    ax.axis("off")
    table = ax.table(cellText=rows, colLabels=["run", "min left", "max left", "min right", "max right"],
                     loc="center", cellLoc="center")
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1.0, 1.4)
    table.auto_set_column_width([0])
    ax.set_title("Chamber pressure extremes, I and II [kPa abs]", fontsize=10)


def full_vehicle_figure(runs: Mapping[str, FullResult], title: str) -> Figure:
    """Body bounce, pitch, roll; chamber II pressures of the four stations; tyre forces."""
    plt = pyplot
    fig, ax = plt.subplots(3, 2, figsize=(11, 9), sharex=True)
    for i, (label, r) in enumerate(runs.items()):
        c = _rgb(label, i)
        ax[0, 0].plot(r.t, r.bounce, color=c, label=label)
        ax[1, 0].plot(r.t, r.pitch, color=c, label=label)
        ax[2, 0].plot(r.t, r.roll, color=c, label=label)
        for s, ls in zip(range(4), ("-", "--", ":", "-.")):
            ax[0, 1].plot(r.t, r.p2[:, s] / 1e3, color=c, ls=ls, lw=1.0, label=f"{label} {('FL', 'FR', 'RL', 'RR')[s]}")
            ax[1, 1].plot(r.t, r.p1[:, s] / 1e3, color=c, ls=ls, lw=1.0)
            ax[2, 1].plot(r.t, r.tyre_force[:, s] / 1e3, color=c, ls=ls, lw=1.0)
    for a, (yl, tt) in zip(ax.flat, (("z_b [m]", "Body bounce"), ("p2 [kPa abs]", "Chamber II (FL -, FR --, RL :, RR -.)"),
                                     ("φ [rad]", "Body pitch (+ lifts the front)"), ("p1 [kPa abs]", "Chamber I"),
                                     ("θ [rad]", "Body roll (+ lifts the right)"), ("ΔF_t [kN]", "Tyre force increments"))):
        a.set(ylabel=yl, title=tt)
        a.grid(True, alpha=0.3)
    for a in ax[2]:
        a.set_xlabel("Time [s]")
    # A symmetric manoeuvre (a twist, pure bounce) leaves a body coordinate at round-off
    # (1e-17): autoscaled, that noise would look like a response, so such a panel keeps a
    # physical scale and says what it shows.
    for a, key, unit, scale in ((ax[0, 0], "bounce", "m", 1e-3), (ax[1, 0], "pitch", "rad", 1e-3),
                                (ax[2, 0], "roll", "rad", 1e-3)):
        peak = max((float(np.max(np.abs(getattr(r, key)))) for r in runs.values()), default=0.0)
        if peak < 1e-9:
            a.set_ylim(-scale, scale)
            a.text(0.5, 0.8, f"zero to round-off: |{key}| <= {peak:.0e} {unit}", transform=a.transAxes,
                   ha="center", fontsize=8)
    ax[0, 0].legend(fontsize=7)
    ax[0, 1].legend(fontsize=6, ncol=2)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def self_levelling_figure(runs: Mapping[str, FullResult], title: str) -> Figure:
    """Ride height error per station, body pitch (absolute), chamber II pressures, pumped volume."""
    plt = pyplot
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), sharex=True)
    for i, (tag, r) in enumerate(runs.items()):
        c = _rgb(tag, i)
        err = r.z + np.asarray(r.vehicle.model.equilibrium.deflection)
        for s, ls in zip(range(4), ("-", "--", ":", "-.")):
            ax[0, 0].plot(r.t, err[:, s] * 1e3, color=c, ls=ls, label=f"{tag} {('FL', 'FR', 'RL', 'RR')[s]}")
            ax[1, 0].plot(r.t, r.p2[:, s] / 1e3, color=c, ls=ls)
        ax[0, 1].plot(r.t, r.pitch + r.vehicle.model.equilibrium.q[1], color=c, label=tag)
        if r.levelled_volume.shape[1]:
            ax[1, 1].plot(r.t, r.levelled_volume.sum(axis=1) * 1e3, color=c, label=tag)
    for a, (yl, tt) in zip(ax.flat, (("[mm]", "Height from design, per station"), ("φ [rad]", "Body pitch from level"),
                                     ("p2 [kPa abs]", "Chamber II pressures"), ("[L]", "Fluid pumped in, all circuits"))):
        a.set(ylabel=yl, title=tt)
        a.grid(True, alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=6)
    for a in ax[1]:
        a.set_xlabel("Time [s]")
    fig.suptitle(title)
    fig.tight_layout()
    return fig
