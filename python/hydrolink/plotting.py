"""Matplotlib figures named after the thesis' figures; written atomically as PNG."""

from __future__ import annotations

from pathlib import Path
from typing import Dict, Sequence, Tuple

import numpy as np

from ._atomic import atomic_path
from .config import DISPLAY_NAMES
from .recording import colour
from .simulation import Result


def _mpl():
    import matplotlib

    matplotlib.use("Agg")  # no screen needed
    import matplotlib.pyplot as plt

    return plt


def time_histories(runs: Dict[str, Result], panels: Sequence[Tuple[str, str, callable]], title: str):
    """One panel per (ylabel, panel title, getter(result) -> array) with every run in it."""
    plt = _mpl()
    fig, axes = plt.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), sharex=True, squeeze=False)
    for ax, (ylabel, panel_title, get) in zip(axes[:, 0], panels):
        for i, (label, res) in enumerate(runs.items()):
            rgb = np.array(colour(label, i)) / 255.0
            ax.plot(res.t, get(res), color=rgb, lw=1.4, label=DISPLAY_NAMES.get(label, label))
        ax.set_ylabel(ylabel)
        ax.set_title(panel_title, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("Time [s]")
    axes[0, 0].legend(fontsize=8, loc="best")
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def save(fig, path) -> Path:
    """Write the figure atomically (a failed or interrupted write leaves no file and keeps
    an existing one) and close it, also when the write fails (open figures pile up)."""
    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120, format=path.suffix.lstrip(".") or "png")
    finally:
        _mpl().close(fig)
    return path


def transmissibility_figure(sweeps, title: str):
    """Figs 4.18-4.21 from {(preset, mode): Transmissibility}."""
    plt = _mpl()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    panels = [("bounce", "sprung", r"$T_{xs} = X_s/X_e$", "Fig 4.18: sprung mass, in-phase input"),
              ("bounce", "unsprung", r"$T_{xu} = X_u/X_e$", "Fig 4.19: unsprung mass, in-phase input"),
              ("roll", "sprung", r"$T_{\theta s} = \Theta_s/\Theta_e$", "Fig 4.20: sprung mass, out-of-phase input"),
              ("roll", "unsprung", r"$T_{\theta u} = \Theta_u/\Theta_e$", "Fig 4.21: unsprung mass, out-of-phase input")]
    for ax, (mode, which, ylabel, panel) in zip(axes.flat, panels):
        for i, ((name, m), tr) in enumerate((k, v) for k, v in sweeps.items() if k[1] == mode):
            ax.plot(tr.freq, getattr(tr, which), color=np.array(colour(name, i)) / 255,
                    label=DISPLAY_NAMES.get(name, name), lw=1.4)
        ax.set_xlabel("Frequency [Hz]")
        ax.set_ylabel(ylabel)
        ax.set_title(panel, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    return fig


def static_properties_figure(data):
    """Figs 3.5-3.8 from hydrolink.studies.static_curves()."""
    from .studies import DEFLECTION, ROLL, VELOCITY

    plt = _mpl()
    fig, axes = plt.subplots(2, 2, figsize=(11, 7.5))
    spec = [("rate", DEFLECTION * 1e3, 1e-3, "Strut deflection z [mm] (extension > 0)", "Suspension rate [kN/m]",
             "Fig 3.5: suspension rate"),
            ("roll", ROLL, 1e-3, "Relative roll angle [rad]", "Roll stiffness [kN m/rad]", "Fig 3.6: roll stiffness"),
            ("bounce_damping", VELOCITY, 1e-3, "Strut velocity [m/s]", "Damping force [kN]",
             "Fig 3.7: one strut, bounce mode"),
            ("roll_damping", VELOCITY, 1e-3, "Strut velocity [m/s]", "Damping force [kN]",
             "Fig 3.8: one strut, roll mode")]
    for ax, (key, x, s, xl, yl, title) in zip(axes.flat, spec):
        for i, (name, d) in enumerate(data.items()):
            ax.plot(x, d[key] * s, color=np.array(colour(name, i)) / 255, lw=1.4, label=DISPLAY_NAMES.get(name, name))
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[0, 0].legend(fontsize=8)
    fig.suptitle("Static properties of the hydro-pneumatic suspensions (Table 3.2 designs)")
    fig.tight_layout()
    return fig
