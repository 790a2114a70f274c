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
    path = Path(path)
    with atomic_path(path) as tmp:
        fig.savefig(tmp, dpi=120, format=path.suffix.lstrip(".") or "png")
    _mpl().close(fig)
    return path
