"""Ride metrics: RMS, ISO 2631-1 frequency-weighted RMS, vibration dose value, crest
factor, acceleration PSDs, RMS dynamic tyre load (road holding) and strut working space
(rattle space), so designs are compared on comfort, holding and space together."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Dict, NamedTuple, Optional, Tuple, TypedDict

import numpy as np
import numpy.typing as npt

from .._typing import FloatArray
from ..validity import flags

if TYPE_CHECKING:
    from ..full_vehicle import FullResult
    from ..simulation import Result

#: ISO 2631-1 weightings (parameters of ISO 8041, Table 3.1 of most meter manuals):
#: band limits f1, f2; a-v transition f3, f4, Q4; upward step f5, Q5, f6, Q6; gain K.
class _Weighting(TypedDict):
    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: Optional[float]
    q5: float
    f6: Optional[float]
    q6: float
    k: float


WEIGHTINGS: Dict[str, _Weighting] = {
    "Wk": dict(f1=0.4, f2=100.0, f3=12.5, f4=12.5, q4=0.63, f5=2.37, q5=0.91, f6=3.35, q6=0.91, k=1.0),
    "Wd": dict(f1=0.4, f2=100.0, f3=2.0, f4=2.0, q4=0.63, f5=None, q5=1.0, f6=None, q6=1.0, k=1.0),
    "We": dict(f1=0.4, f2=100.0, f3=1.0, f4=1.0, q4=0.63, f5=None, q5=1.0, f6=None, q6=1.0, k=1.0),
}


def _mul(p: Sequence[float] | FloatArray, q: Sequence[float] | FloatArray) -> FloatArray:
    """The product of two polynomials' coefficients (highest power first), as float64."""
    return np.convolve(np.asarray(p, np.float64), np.asarray(q, np.float64))


def _weighting_ba(name: str) -> tuple[FloatArray, FloatArray]:
    """Analogue transfer function (b, a) of a weighting, the product of band limiting,
    a-v transition and upward step (ISO 2631-1 Annex A)."""
    if name not in WEIGHTINGS:
        raise ValueError(f"weighting: expected one of {', '.join(map(repr, WEIGHTINGS))}, got {name!r}")
    p = WEIGHTINGS[name]
    w1, w2, w3, w4 = (2 * math.pi * p[k] for k in ("f1", "f2", "f3", "f4"))
    q1 = 1 / math.sqrt(2)
    b = _mul([1.0, 0.0, 0.0], [w2**2])  # high-pass s^2 times low-pass w2^2
    a = _mul([1.0, w1 / q1, w1**2], [1.0, w2 / q1, w2**2])
    b = _mul(b, [1.0 / w3, 1.0])  # a-v transition (1 + s/w3) / (1 + s/(Q4 w4) + s^2/w4^2)
    a = _mul(a, [1.0 / w4**2, 1.0 / (p["q4"] * w4), 1.0])
    if p["f5"] is not None and p["f6"] is not None:  # upward step
        w5, w6 = 2 * math.pi * p["f5"], 2 * math.pi * p["f6"]
        # (s^2/w5^2 + s/(Q5 w5) + 1) (w5/w6)^2 / (s^2/w6^2 + s/(Q6 w6) + 1)
        b = _mul(b, np.array([1.0, w5 / p["q5"], w5**2]) / w6**2)
        a = _mul(a, np.array([1.0, w6 / p["q6"], w6**2]) / w6**2)
    return np.asarray(b, float) * p["k"], np.asarray(a, float)


def weighting_response(frequency: npt.ArrayLike, weighting: str = "Wk") -> FloatArray:
    """abs(W(f)) of an ISO 2631-1 weighting (one of :data:`WEIGHTINGS`) at ``frequency`` [Hz]."""
    b, a = _weighting_ba(weighting)
    s = 2j * np.pi * np.asarray(frequency, float)
    return np.abs(np.polyval(b, s) / np.polyval(a, s))


def _signal(values: npt.ArrayLike, fs: float) -> FloatArray:
    x = np.asarray(values, float)
    if x.ndim != 1 or x.size < 2:
        raise ValueError(f"signal: expected a 1-D array of at least 2 samples, got shape {x.shape}")
    if not np.all(np.isfinite(x)):
        raise ValueError("signal: expected finite values, got NaN or inf")
    if isinstance(fs, bool) or not isinstance(fs, (int, float, np.floating)) or not (fs > 0 and math.isfinite(fs)):
        raise ValueError(f"fs: expected a sampling rate > 0 Hz, got {fs!r}")
    return x


def weighted(signal: npt.ArrayLike, fs: float, weighting: str = "Wk") -> FloatArray:
    """The signal filtered by an ISO 2631-1 weighting: the analogue filter discretised by the
    bilinear transform (as ISO 8041's reference code). Accurate where f << fs / 2; with a
    1 kHz signal the warping is under 1 % up to 80 Hz.

    Args:
        signal: 1-D, at least 2 finite samples, uniformly sampled.
        fs: sampling rate [Hz], > 0.
        weighting: one of :data:`WEIGHTINGS` ("Wk", "Wd", "We").
    """
    from scipy import signal as sig

    x = _signal(signal, fs)
    b, a = _weighting_ba(weighting)
    bz, az = sig.bilinear(b, a, fs)
    out: FloatArray = np.asarray(sig.lfilter(bz, az, x), float)
    return out


def rms(values: npt.ArrayLike) -> float:
    """Root mean square of the samples (unweighted, in their unit)."""
    x = np.asarray(values, float)
    return float(np.sqrt(np.mean(x * x)))


def weighted_rms(signal: npt.ArrayLike, fs: float, weighting: str = "Wk") -> float:
    """ISO 2631-1 frequency-weighted RMS: "Wk" vertical, "Wd" horizontal (m/s^2), "We"
    rotational (rad/s^2); ``fs`` [Hz] > 0 (see :func:`weighted`)."""
    return rms(weighted(signal, fs, weighting))


def vdv(signal: npt.ArrayLike, fs: float, weighting: Optional[str] = "Wk") -> float:
    """Vibration dose value (int a_w^4 dt)^(1/4) [m/s^1.75] (ISO 2631-1 6.3.2); ``weighting``
    None: of the signal as it is."""
    x = weighted(signal, fs, weighting) if weighting else _signal(signal, fs)
    return float((np.sum(x**4) / fs) ** 0.25)


def crest_factor(signal: npt.ArrayLike, fs: float, weighting: Optional[str] = "Wk") -> float:
    """Peak / RMS of the weighted signal, >= 1 (ISO 2631-1: the basic method is fine below 9);
    ``weighting`` None: of the signal as it is."""
    x = weighted(signal, fs, weighting) if weighting else _signal(signal, fs)
    return float(np.max(np.abs(x)) / rms(x))


class Spectrum(NamedTuple):
    """A one-sided PSD: frequencies [Hz] and densities [unit^2/Hz]."""

    f: FloatArray
    density: FloatArray


def psd(signal: npt.ArrayLike, fs: float, resolution: float = 0.1) -> Spectrum:
    """One-sided Welch PSD (f [Hz], G [unit^2/Hz]) with about ``resolution`` Hz bins
    (``fs`` [Hz] > 0); unpacks as ``f, g = psd(...)``."""
    from scipy import signal as sig

    x = _signal(signal, fs)
    nper = int(min(x.size, 2 ** math.ceil(math.log2(fs / resolution))))
    f, g = sig.welch(x, fs=fs, nperseg=nper)
    return Spectrum(np.asarray(f, float), np.asarray(g, float))


#: The keys of :func:`ride_metrics` of any vehicle: (unit, meaning). Vertical is the body's
#: bounce acceleration at its c.g. (qdd[:, 0]), roll its roll acceleration; tyre loads and
#: working spaces over every station, the worst one.
RIDE_METRICS: Dict[str, Tuple[str, str]] = {
    "rms_vertical_acceleration": ("m/s^2", "RMS of the unweighted vertical acceleration (comfort)"),
    "weighted_rms_vertical": ("m/s^2", "RMS of the Wk-weighted vertical acceleration, ISO 2631-1 (comfort)"),
    "weighted_rms_roll": ("rad/s^2", "RMS of the We-weighted roll acceleration, ISO 2631-1 (comfort)"),
    "vdv_vertical": ("m/s^1.75", "vibration dose value of the Wk-weighted vertical acceleration (shocks)"),
    "crest_factor_vertical": ("-", "peak / RMS of the Wk-weighted vertical acceleration (> 9: use the VDV)"),
    "rms_dynamic_tyre_load": ("-", "RMS dynamic tyre load over the static one, the largest of the stations (road holding)"),
    "rms_working_space": ("m", "RMS strut deflection about equilibrium, the largest of the stations (suspension space)"),
    "peak_working_space": ("m", "largest magnitude of the strut deflection about equilibrium, any station (suspension space)"),
}
#: The further keys of a full vehicle's :func:`ride_metrics` (it pitches): (unit, meaning).
PITCH_METRICS: Dict[str, Tuple[str, str]] = {
    "weighted_rms_pitch": ("rad/s^2", "RMS of the We-weighted pitch acceleration, ISO 2631-1 (comfort; full vehicles)"),
}


def ride_metrics(res: Result | FullResult, skip: float = 0.0) -> Dict[str, float]:
    """Comfort, road holding and working space of one run (hl.Result or hl.FullResult) from
    ``skip`` [s] on (the start's transient left out). Needs a uniform time grid of at least
    16 samples after ``skip`` (ValueError otherwise). Returns {key: value} with the keys of
    :data:`RIDE_METRICS` (listed below with their units), for a full vehicle those of
    :data:`PITCH_METRICS` after them, and, for a design search to exclude
    invalid designs, a bool ``flag_<condition>`` per condition of hl.validity.CONDITIONS
    (True: the run's ``res.warnings`` has it, anywhere in the run)."""
    sel = res.t >= skip
    t = res.t[sel]
    if t.size < 16:
        raise ValueError(f"skip: leaves {t.size} samples; expected at least 16")
    dt = np.diff(t)
    if not np.allclose(dt, dt[0], rtol=1e-6):
        raise ValueError("ride_metrics: expected a uniform time grid")
    fs = 1.0 / dt[0]
    from ..full_vehicle import FullResult

    full = isinstance(res, FullResult)
    vehicle = res.vehicle if isinstance(res, FullResult) else res.config
    az, aroll = res.qdd[sel, 0], res.qdd[sel, 2 if full else 1]
    static_tyre = np.asarray(vehicle.model.equilibrium.tyre_load)  # N per station, from the equilibrium solve
    out = {
        "rms_vertical_acceleration": rms(az),
        "weighted_rms_vertical": weighted_rms(az, fs, "Wk"),
        "weighted_rms_roll": weighted_rms(aroll, fs, "We"),
        "vdv_vertical": vdv(az, fs, "Wk"),
        "crest_factor_vertical": crest_factor(az, fs, "Wk"),
        "rms_dynamic_tyre_load": float(max(rms(res.tyre_force[sel, s]) / static_tyre[s] for s in range(static_tyre.size))),
        "rms_working_space": float(max(rms(res.z[sel, s]) for s in range(res.z.shape[1]))),
        "peak_working_space": float(np.abs(res.z[sel]).max()),
    }
    if full:
        out["weighted_rms_pitch"] = weighted_rms(res.qdd[sel, 1], fs, "We")
    # bool columns: True where the model's assumptions broke anywhere in the run (validity.flags)
    out.update(flags(res.warnings))
    return out


if ride_metrics.__doc__:  # None under python -OO
    ride_metrics.__doc__ += "\n\n" + "\n".join(f"    {k} [{u}]\n        {m}"
                                              for k, (u, m) in {**RIDE_METRICS, **PITCH_METRICS}.items()) + "\n"
