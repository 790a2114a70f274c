"""The two fidelity levels side by side: the thesis' incompressible model and the
compressible one (Sec. 6.4's future work). Convergence of one to the other, the modes of
both linearised at rest, their transmissibility, and a manoeuvre run at both. Used by
scenarios/compressible_hydraulics.py and the reproduction report."""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Dict, Iterable, List, Optional, Sequence, Tuple, TypedDict

import numpy as np
import numpy.typing as npt

from .. import excitation
from ..compressible import CompressibleHydraulics
from ..config import Config
from .presets import preset
from ..analysis.modes import modes
from ..simulation import Result, simulate
from ..validity import collecting
from .studies import METHODS, SWEEP_SETTINGS

if TYPE_CHECKING:
    from ..analysis.frequency_response import Transmissibility

#: Bulk-modulus multipliers of the convergence study; the pipe inertance is divided by them.
FACTORS = (1.0, 10.0, 100.0, 1000.0)


def verification_hydraulics(base: Optional[CompressibleHydraulics] = None) -> CompressibleHydraulics:
    """The compressible model with nothing the thesis model lacks but compressibility and
    inertance: laminar pipes without entry/exit losses, a 10 Pa orifice blend."""
    base = base or CompressibleHydraulics()
    return dataclasses.replace(base, turbulent_friction=False, entry_loss=0.0, exit_loss=0.0,
                               orifice_transition_pressure=10.0)


ConvergenceInput = Tuple[Optional[excitation.RoadInput], Optional[excitation.AccelerationInput], float]


def convergence_inputs() -> Dict[str, ConvergenceInput]:
    """name -> (road, lateral, t_end) of the convergence study: a 0.02 m out-of-phase bump
    (every pressure stays positive) and the 0.3 g lane change."""
    return {"bump": (excitation.half_sine(0.02, 0.2, 0.1, "out-of-phase"), None, 1.0),
            "lane change": (None, excitation.lane_change(start=0.2), 4.0)}


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def convergence(cfg: Optional[Config] = None, factors: Sequence[float] = FACTORS, rtol: float = 1e-9) -> Dict[str, List[Tuple[float, float]]]:
    """input -> [(factor, max |q_c - q_i| / max |q_i| of the input's main coordinate)] as the
    bulk modulus grows by ``factor`` and the pipe inertance shrinks by it."""
    cfg = (cfg or preset("IC-3"))
    ver = verification_hydraulics(cfg.compressible)
    out: Dict[str, List[Tuple[float, float]]] = {}
    for name, (road, lateral, t_end) in convergence_inputs().items():
        ref = simulate(cfg, road=road, lateral=lateral, t_end=t_end, dt=2e-3, method="bdf", rtol=rtol)
        col = 1  # both inputs excite roll
        scale = np.abs(ref.q[:, col]).max()
        rows = []
        for f in factors:
            comp = dataclasses.replace(ver, bulk_modulus=ver.bulk_modulus * f, inertance_factor=1.0 / f)
            res = simulate(cfg.replace(compressible=comp), road=road, lateral=lateral, t_end=t_end, dt=2e-3,
                           rtol=rtol, fidelity="compressible", method=METHODS["compressible"])
            rows.append((float(f), float(np.abs(res.q[:, col] - ref.q[:, col]).max() / scale)))
        out[name] = rows
    return out


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def both(cfg: Config, road: Optional[excitation.RoadInput] = None,
         lateral: Optional[excitation.AccelerationInput] = None, t_end: float = 5.0,
         dt: float = 1e-3) -> Dict[str, Result]:
    """The same run at both fidelities: {"<name>-incompressible": ..., "<name>-compressible": ...}
    (labels without spaces: they are Rerun entity paths); the arguments as for hl.simulate."""
    return {f"{cfg.name}-{fid}": simulate(cfg, road=road, lateral=lateral, t_end=t_end, dt=dt, fidelity=fid,
                                          method=METHODS[fid])
            for fid in ("incompressible", "compressible")}


class ModeRow(TypedDict):
    """One row of :func:`mode_table`."""

    preset: str
    fidelity: str
    roll_hz: float  #: Hz, the sprung roll mode
    roll_zeta: float  #: -, its damping ratio
    bounce_hz: float  #: Hz, the sprung bounce mode
    bounce_zeta: float  #: -, its damping ratio
    hydraulic_hz: List[float]  #: Hz, the oscillatory hydraulic modes
    fastest_s: float  #: s, the fastest real mode's time constant (NaN: none)
    slowest_body_s: float  #: s, 1 / (2 pi f) of the slowest mechanical mode


def mode_table(presets: Iterable[str] = ("unconnected", "IC-3"), gravity_roll_moment: bool = False) -> List[ModeRow]:
    """Per preset and fidelity: the sprung roll and bounce modes (frequency, damping ratio),
    the hydraulic modes, and the fastest real mode (what makes the model stiff)."""
    rows: List[ModeRow] = []
    for name in presets:
        cfg = preset(name)
        for fid in ("incompressible", "compressible"):
            ms = modes(cfg, fid, gravity_roll_moment=gravity_roll_moment)
            osc = [m for m in ms if m.frequency > 0]
            mech = [m for m in osc if m.kind == "mechanical"]
            roll = next(m for m in mech if m.dominant in ("theta_s", "theta_s_dot"))
            bounce = next(m for m in mech if m.dominant in ("x_s", "x_s_dot"))
            real = [m for m in ms if m.frequency == 0.0]
            rows.append(ModeRow(preset=name, fidelity=fid, roll_hz=roll.frequency, roll_zeta=roll.damping_ratio,
                             bounce_hz=bounce.frequency, bounce_zeta=bounce.damping_ratio,
                             hydraulic_hz=[m.frequency for m in osc if m.kind == "hydraulic"],
                             fastest_s=min((m.time_constant for m in real), default=float("nan")),
                             slowest_body_s=max(1.0 / (2 * np.pi * m.frequency) for m in mech)))
    return rows


#: Frequencies of the two-fidelity sweeps: the thesis' 0.2-12 Hz and on to 30 Hz, where the
#: oil's compliance starts to show.
SWEEP = np.unique(np.concatenate([np.linspace(0.3, 2.0, 18), np.linspace(2.5, 12.0, 20), np.linspace(14.0, 30.0, 9)]))


def sweeps(presets: Iterable[str] = ("IC-3",), modes: Sequence[str] = ("bounce", "roll"),
           freqs: Optional[npt.ArrayLike] = None,
           progress: bool = False) -> Dict[Tuple[str, str, str], Transmissibility]:
    """(preset, mode, fidelity) -> Transmissibility, without the gravity roll moment (the
    thesis' sweeps, see the reproduction report)."""
    from ..analysis.frequency_response import transmissibility

    grid = SWEEP if freqs is None else freqs
    out: Dict[Tuple[str, str, str], Transmissibility] = {}
    for name in presets:
        cfg = preset(name).replace(gravity_roll_moment=False)
        for mode in modes:
            for fid in ("incompressible", "compressible"):
                out[(name, mode, fid)] = transmissibility(cfg, grid, mode, progress=progress, fidelity=fid,
                                                          label=f"{name} {fid}", method=METHODS[fid], **SWEEP_SETTINGS)
    return out
