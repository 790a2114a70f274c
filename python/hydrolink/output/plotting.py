"""Matplotlib for any run: every run of a dict in one figure per panel, written atomically
(a failed write leaves no file). The thesis' own figures are in hydrolink.thesis.figures."""

from __future__ import annotations

import os
import textwrap
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, Optional, Protocol, Union

import matplotlib
import numpy as np
import numpy.typing as npt
from matplotlib.axes import Axes
from matplotlib.figure import Figure

matplotlib.use("Agg")  # no screen needed: every figure is written to a file
from matplotlib import pyplot as pyplot  # noqa: E402  (after the backend is chosen; re-exported)

from ..config import DISPLAY_NAMES
from ..validity import Finding
from .atomic import atomic_path
from .recording import colour


class _Timed(Protocol):
    """A run: roll-plane Result or FullResult (anything with its time samples ``t``)."""

    @property
    def t(self) -> npt.NDArray[np.float64]: ...

    @property
    def warnings(self) -> list[Finding]: ...



#: One panel of :func:`time_histories`: (y label, panel title, getter(result) -> samples),
#: or for a panel of absolute pressure also the pressure [Pa] of one unit of its axis (1e3 for
#: kPa): the panel then draws the vapour pressure, below which the thesis' model is unphysical.
Panel = Union[tuple[str, str, Callable[[Any], npt.ArrayLike]], tuple[str, str, Callable[[Any], npt.ArrayLike], float]]


def _pressure_unit(panel: Panel) -> Optional[float]:
    return panel[3] if len(panel) == 4 else None


def _mark_findings(ax: Axes, runs: Mapping[str, _Timed]) -> None:
    """Shade, in each run's colour, the spans where one of its findings holds."""
    for i, (label, res) in enumerate(runs.items()):
        rgb = np.array(colour(label, i)) / 255.0
        for f in res.warnings:
            for a, b in f.spans:
                ax.axvspan(a, b, color=rgb, alpha=0.15, lw=0)


def _findings_note(runs: Mapping[str, _Timed]) -> str:
    held: dict[str, list[str]] = {}
    for label, res in runs.items():
        for f in res.warnings:
            held.setdefault(f.condition, []).append(DISPLAY_NAMES.get(label, label))
    if not held:
        return ""
    return ("Shaded: where a run leaves the model's range (res.warnings): "
            + "; ".join(f"{c} in {', '.join(dict.fromkeys(names))}" for c, names in held.items()))


def time_histories(runs: Mapping[str, _Timed], panels: Sequence[Panel], title: str) -> Figure:
    """One panel per (ylabel, panel title, getter(result) -> array) with every run in it,
    each run in its colour (:func:`hydrolink.output.recording.colour`) and named by
    :data:`hydrolink.DISPLAY_NAMES` where it has a thesis name. Where a run's findings hold
    (``res.warnings``: cavitation, large angles, ...) the panels are shaded in its colour and
    a note below says which; a pressure panel (a :data:`Panel` with its unit) draws the
    vapour pressure."""
    fig, axes = pyplot.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), sharex=True, squeeze=False)
    for ax, panel in zip(axes[:, 0], panels):
        ylabel, panel_title, get = panel[0], panel[1], panel[2]
        _mark_findings(ax, runs)
        for i, (label, res) in enumerate(runs.items()):
            rgb = np.array(colour(label, i)) / 255.0
            ax.plot(res.t, get(res), color=rgb, lw=1.4, label=DISPLAY_NAMES.get(label, label))
        unit = _pressure_unit(panel)
        if unit is not None and runs:
            first: Any = next(iter(runs.values()))  # a Result (its config) or a FullResult (its vehicle's)
            pv = (first.config if hasattr(first, "config") else first.vehicle).compressible.vapour_pressure
            ax.axhline(pv / unit, color="k", ls="--", lw=0.9)
            ax.annotate(f"vapour pressure ({pv / 1e3:g} kPa abs): below it real oil cavitates, "
                        "the incompressible model does not", (0.01, pv / unit), xycoords=("axes fraction", "data"),
                        xytext=(0, 3), textcoords="offset points", fontsize=7)
        ax.set_ylabel(ylabel)
        ax.set_title(panel_title, fontsize=10)
        ax.grid(True, alpha=0.3)
    axes[-1, 0].set_xlabel("Time [s]")
    axes[0, 0].legend(fontsize=8, loc="best")
    fig.suptitle(title)
    note = _findings_note(runs)
    if note:
        lines = textwrap.wrap(note, 130)
        fig.text(0.01, 0.005, "\n".join(lines), fontsize=7, va="bottom")
        height = fig.get_size_inches()[1]
        fig.tight_layout(rect=(0, min(0.5, (0.05 + 0.12 * len(lines)) / height), 1, 1))  # 7 pt: about 0.12 in a line
    else:
        fig.tight_layout()
    return fig


def save(fig: Figure, path: str | os.PathLike[str]) -> Path:
    """Write the figure atomically (a failed or interrupted write leaves no file and keeps
    an existing one) and close it, also when the write fails (open figures pile up)."""
    path = Path(path)
    try:
        with atomic_path(path) as tmp:
            fig.savefig(tmp, dpi=120, format=path.suffix.lstrip(".") or "png")
    finally:
        pyplot.close(fig)
    return path
