"""Matplotlib for any run: every run of a dict in one figure per panel, written atomically
(a failed write leaves no file). The thesis' own figures are in hydrolink.thesis.figures."""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Protocol, TypeVar

import matplotlib
import numpy as np
import numpy.typing as npt
from matplotlib.figure import Figure

matplotlib.use("Agg")  # no screen needed: every figure is written to a file
from matplotlib import pyplot as pyplot  # noqa: E402  (after the backend is chosen; re-exported)

from ..config import DISPLAY_NAMES
from ..simulation import Result
from .atomic import atomic_path
from .recording import colour


#: One panel of :func:`time_histories`: (y label, panel title, getter(result) -> samples).
Panel = tuple[str, str, Callable[[Result], npt.ArrayLike]]


class _Timed(Protocol):
    """A run: roll-plane Result or FullResult (anything with its time samples ``t``)."""

    @property
    def t(self) -> npt.NDArray[np.float64]: ...


_Run = TypeVar("_Run", bound=_Timed)


def time_histories(runs: Mapping[str, _Run], panels: Sequence[tuple[str, str, Callable[[_Run], npt.ArrayLike]]],
                   title: str) -> Figure:
    """One panel per (ylabel, panel title, getter(result) -> array) with every run in it,
    each run in its colour (:func:`hydrolink.output.recording.colour`) and named by
    :data:`hydrolink.DISPLAY_NAMES` where it has a thesis name."""
    fig, axes = pyplot.subplots(len(panels), 1, figsize=(8, 2.6 * len(panels)), sharex=True, squeeze=False)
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
