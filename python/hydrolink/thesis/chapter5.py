"""The thesis' Chapter 5 studies: IC-3 with the fixed orifice a_1 = 2e-4 m^2 against the
multi-stage damper (thesis reading notes: Chapter 5's fixed-orifice comparisons use a_1), and the
random-road ride. Shared by the scenario scripts and the reproduction report."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Dict, Optional, Tuple, Union

import numpy as np
import numpy.typing as npt

from .. import excitation
from .._typing import FloatArray
from ..analysis import roads
from . import studies
from ..analysis.static import DamperCharacteristic, damper_characteristic
from ..config import G, Config
from .presets import preset
from ..dampers import MultiStageDamper
from ..analysis.frequency_response import Transmissibility, transmissibility
from ..analysis.metrics import Spectrum, psd, ride_metrics
from ..simulation import Result, simulate
from ..validity import collecting

#: (t, left, right) of a two-track road profile: s, m, m.
Profile = Tuple[FloatArray, FloatArray, FloatArray]

A1 = 2e-4  #: m^2, the fixed orifice of Chapter 5 (Sec. 5.2.2)
LABELS = {"fixed": "IC-3, fixed orifice", "multistage": "IC-3, multi-stage damper"}


def configs(base: str = "IC-3", damper: Optional[MultiStageDamper] = None, **changes: object) -> Dict[str, Config]:
    """{"fixed": base with a = a_1, "multistage": base with the multi-stage damper}."""
    cfg = preset(base).replace(orifice_area=A1, **changes)
    return {"fixed": cfg.replace(name=f"{base} fixed"),
            "multistage": cfg.replace(name=f"{base} multi-stage", damper=damper or MultiStageDamper())}


def compare(study: str, t_end: Optional[float] = None, dt: float = 1e-3, **overrides: float) -> Dict[str, Result]:
    """A Chapter 4 study (e.g. "right_wheel_step", "lane_change") for both dampers."""
    # overrides are the input's parameters (studies.INPUTS' keys), none of run()'s own names.
    return studies.run(study, t_end=t_end, dt=dt, configs=configs(), **overrides)  # type: ignore[arg-type]


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def steady_harmonic(frequency: float = 6.0, amplitude: float = 0.01, cycles: int = 60,
                    dt: float = 2e-4) -> Dict[str, Result]:
    """Fig 5.13: 0.01 m out-of-phase input near 6 Hz, both dampers, run ``cycles`` cycles
    (steady state); returns {kind: Result}."""
    road = excitation.harmonic(amplitude, frequency, "out-of-phase")
    return {k: simulate(c, road=road, t_end=cycles / frequency, dt=dt, method=studies.METHODS["incompressible"])
            for k, c in configs().items()}


def strut_velocity_vs_frequency(freqs: Optional[npt.ArrayLike] = None,
                                progress: bool = False) -> Tuple[FloatArray, FloatArray]:
    """Fig 5.7: strut-velocity amplitude [m/s] under 0.01 m out-of-phase input, multi-stage
    IC-3; returns (freqs, amplitude)."""
    f = np.linspace(0.5, 8.0, 31) if freqs is None else np.asarray(freqs, float)
    cfg = configs()["multistage"].replace(gravity_roll_moment=False)
    tr = transmissibility(cfg, f, "roll", 0.01, progress=progress, label="multi-stage",
                          method=studies.METHODS["incompressible"], **studies.SWEEP_SETTINGS)
    assert tr.strut_velocity is not None  # a sweep by time integration measures it
    return f, tr.strut_velocity[:, 0]


def crossing(x: npt.ArrayLike, y: npt.ArrayLike, level: float) -> float:
    """First x where y rises through ``level`` (linear interpolation); NaN if never."""
    xs, ys = np.asarray(x, float), np.asarray(y, float)
    rising = np.flatnonzero((ys[:-1] < level) & (ys[1:] >= level))
    if rising.size == 0:
        return float("nan")
    i = rising[0]
    return float(xs[i] + (level - ys[i]) * (xs[i + 1] - xs[i]) / (ys[i + 1] - ys[i]))


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def peak_strut_velocity_vs_lateral(amplitudes: Optional[npt.ArrayLike] = None, t_end: float = 8.0,
                                   **overrides: float) -> Tuple[FloatArray, FloatArray]:
    """Fig 5.8: peak strut velocity [m/s] of IC-3 with the fixed orifice a_1 under rounded-
    step lateral accelerations of the given final values [m/s^2]; ``overrides`` (rate,
    start) change the steady turn's other inputs."""
    a = np.linspace(0.5, 0.3 * G, 6) if amplitudes is None else np.asarray(amplitudes, float)
    cfg = configs()["fixed"]
    out = []
    for ai in a:
        _, lateral = studies.inputs("steady_turn", **{**overrides, "amplitude": float(ai)})
        r = simulate(cfg, lateral=lateral, t_end=t_end, dt=2e-3, method=studies.METHODS["incompressible"])
        out.append(float(np.abs(r.zd).max()))
    return a, np.array(out)


def characteristics(tunings: Iterable[float] = (0.8, 1.0, 1.2),
                    velocity: Optional[npt.ArrayLike] = None) -> Dict[Union[str, float], DamperCharacteristic]:
    """Figs 5.1-5.3, 5.5, 5.6: {delta: DamperCharacteristic} of the multi-stage IC-3 strut
    in the roll mode, plus the fixed orifice a_1 under "fixed"."""
    v = np.linspace(0.0, 0.5, 251) if velocity is None else np.asarray(velocity, float)
    out: Dict[Union[str, float], DamperCharacteristic] = {"fixed": damper_characteristic(configs()["fixed"], v)}
    for d in tunings:
        out[d] = damper_characteristic(configs(damper=MultiStageDamper(tuning=d))["multistage"], v)
    return out


def damper_sweeps(freqs: Optional[npt.ArrayLike] = None,
                  progress: bool = False) -> Dict[Tuple[str, str], Transmissibility]:
    """Figs 5.16-5.19: {(kind, mode): Transmissibility}, the reading without the gravity
    roll moment (as Chapter 4's, which reproduces Table 4.2)."""
    f = studies.SWEEP_FREQUENCIES if freqs is None else freqs
    out: Dict[Tuple[str, str], Transmissibility] = {}
    for kind, cfg in configs(gravity_roll_moment=False).items():
        for mode in ("bounce", "roll"):
            out[(kind, mode)] = transmissibility(cfg, f, mode, 0.01, progress=progress, label=kind,
                                                 method=studies.METHODS["incompressible"], **studies.SWEEP_SETTINGS)
    return out


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def random_road(road: str = "asphalt", speed: float = 20.0, duration: float = 60.0, seed: int = 1,
                presets: Iterable[str] = ("unconnected", "IC-3"), dt: float = 1e-3,
                tracks: str = "identical") -> Tuple[Profile, Dict[str, Result]]:
    """Sec. 5.5.2: every preset with the fixed orifice a_1 and the multi-stage damper on one
    seeded random road. Returns ((t, left, right), {label: Result})."""
    t, left, right = roads.two_track_profile(road, speed, duration, dt, seed=seed, tracks=tracks)
    profile = excitation.sampled_road(t, left, right)
    runs: Dict[str, Result] = {}
    for name in presets:
        for kind, cfg in configs(base=name).items():
            runs[f"{name} {kind}"] = simulate(cfg, road=profile, t_end=duration, dt=dt,
                                              method=studies.METHODS["incompressible"])
    return (t, left, right), runs


def ride_table(runs: Dict[str, Result], skip: float = 5.0) -> Dict[str, Dict[str, float]]:
    """:func:`hydrolink.metrics.ride_metrics` of each run after ``skip`` s, by label."""
    return {label: ride_metrics(r, skip=skip) for label, r in runs.items()}


def acceleration_psd(r: Result, skip: float = 5.0, resolution: float = 0.1, which: int = 0) -> Spectrum:
    """Welch PSD of the sprung vertical (which=0) or roll (1) acceleration (Figs 5.25, 5.26)."""
    sel = r.t >= skip
    return psd(r.qdd[sel, which], 1.0 / (r.t[1] - r.t[0]), resolution)


def road_psd_curves(road: str, speed: float, t: FloatArray, x: FloatArray,
                    resolution: float = 0.05) -> Tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
    """(f, eq 5.7 one-sided per Hz, Welch f, Welch G) of a generated profile (Fig 5.24)."""
    from scipy import signal

    fs = 1.0 / (t[1] - t[0])
    fw, gw = signal.welch(x, fs=fs, nperseg=int(min(len(x), 2 ** np.ceil(np.log2(fs / resolution)))))
    f = np.logspace(-1, np.log10(30), 200)
    return f, 4 * np.pi * roads.psd(road, speed, 2 * np.pi * f), np.asarray(fw, float), np.asarray(gw, float)
