"""Transmissibility (Sec. 4.5, Figs 4.18-4.21, Tables 4.1-4.2): by time integration to
steady state in parallel C++ threads, and analytically for the linearised model."""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Optional, Union

import numpy as np
import numpy.typing as npt

from .. import _core
from .._typing import FloatArray
from .._worker import run_cancellable
from ..compressible import fidelity_code
from ..config import Config
from ..solver import METHODS, SimulationError, check_method, default_method

from ..full_vehicle import FullVehicle

#: The modes of each vehicle: the roll plane's (Sec. 4.2.2) and the full vehicle's.
MODES = {"bounce": _core.ResponseMode.bounce, "roll": _core.ResponseMode.roll}
FULL_MODES = {"heave": _core.ResponseMode.bounce, "roll": _core.ResponseMode.roll,
              "pitch": _core.ResponseMode.pitch, "warp": _core.ResponseMode.warp}

Vehicle = Union[Config, FullVehicle]


@dataclass(frozen=True)
class Transmissibility:
    """freq [Hz]; sprung, unsprung: the body's and the axles' amplitude of the mode's
    coordinate over the road's. Roll plane: T_xs, T_xu (bounce) = X / X_e, or T_theta_s,
    T_theta_u (roll) = Theta / Theta_e with Theta_e = 2 amplitude / (l_wl + l_wr) (reading
    notes item 5). Full vehicle (q = z_b, phi, theta, z_f, theta_f, z_r, theta_r): "heave"
    (all wheels in phase) z_b and (z_f + z_r) / 2 over the amplitude; "roll" (left against
    right) theta and (theta_f + theta_r) / 2 over Theta_e (averaged over the axles);
    "pitch" (front against rear) phi and (z_f - z_r) / l over Phi_e = 2 amplitude / l (l
    the wheelbase); "warp" (FL and RR against FR and RL) the body's roll theta (a rigid
    body cannot warp: the share of the road's warp that rolls it) and the axles' warp
    (theta_f - theta_r) / 2, over Theta_e. A full vehicle of two identical axles split from
    a roll-plane config has the roll plane's bounce and roll curves (tested). cycles:
    cycles to steady state; amplitude: the raw amplitudes of every coordinate."""

    freq: FloatArray  #: (n,) Hz, > 0
    sprung: FloatArray  #: (n,) -, the body's transmissibility of the mode (T_xs, T_theta_s, ...)
    unsprung: FloatArray  #: (n,) -, the axles' (T_xu, T_theta_u, ...)
    cycles: npt.NDArray[np.int_]  #: (n,) cycles run to steady state (0: linear)
    converged: npt.NDArray[np.bool_]  #: (n,) whether each frequency settled
    #: (n, nq) half peak-to-peak of each coordinate (x_s [m], theta_s [rad], x_u [m], theta_u
    #: [rad]; or the full vehicle's seven)
    amplitude: FloatArray
    mode: str  #: "bounce" or "roll"; full vehicle "heave", "roll", "pitch" or "warp"
    input_amplitude: float  #: m, the road amplitude at each tyre
    label: str = ""  #: for legends
    wall_time: float = 0.0  #: s, of the sweep
    rate_amplitude: Optional[FloatArray] = None  #: (n, nq) amplitudes of the rates
    strut_velocity: Optional[FloatArray] = None  #: (n, nstation) m/s, strut velocity amplitude (Fig 5.7)


def _mode(vehicle: Vehicle, mode: str) -> _core.ResponseMode:
    modes = FULL_MODES if isinstance(vehicle, FullVehicle) else MODES
    if mode not in modes:
        raise ValueError(f"mode: expected one of {', '.join(map(repr, modes))} for a "
                         f"{'full vehicle' if isinstance(vehicle, FullVehicle) else 'roll-plane Config'}, got {mode!r}")
    return modes[mode]


def _check_vehicle(vehicle: object) -> Vehicle:
    if not isinstance(vehicle, (Config, FullVehicle)):
        raise ValueError(f"vehicle: expected a hydrolink Config or FullVehicle, got {type(vehicle).__name__}")
    return vehicle


def _name(vehicle: Vehicle) -> str:
    return vehicle.label if isinstance(vehicle, FullVehicle) else vehicle.name


def _settings(mode: _core.ResponseMode, amplitude: float, tolerance: float, rtol: float, atol: float, max_cycles: int,
              max_time: float, samples_per_cycle: int, fidelity: str = "incompressible",
              method: Optional[str] = None, chain_length: int = 1) -> _core.SteadyStateSettings:
    s = _core.SteadyStateSettings()
    s.chain_length = int(chain_length)
    s.mode = mode
    s.amplitude = float(amplitude)
    s.tolerance = float(tolerance)
    s.max_cycles = int(max_cycles)
    s.max_time = float(max_time)
    s.samples_per_cycle = int(samples_per_cycle)
    opts = _core.SolverOptions()
    opts.rtol, opts.atol = float(rtol), float(atol)
    # By default the method measured fastest per fidelity (default_method): the compressible
    # model is stiff (the core refuses the explicit pairs for it, a ValueError).
    method = default_method(fidelity) if method is None else method
    check_method(method, fidelity)
    opts.method = METHODS[method]
    s.solver = opts
    s.fidelity = fidelity_code(fidelity)
    return s


def transmissibility(vehicle: Vehicle, freqs: npt.ArrayLike, mode: str = "bounce", amplitude: float = 0.01, *,
                     threads: Optional[int] = None, progress: Optional[bool] = None, tolerance: float = 1e-3,
                     rtol: float = 1e-6, atol: float = 1e-9, max_cycles: int = 4000, max_time: float = 400.0,
                     samples_per_cycle: int = 32, label: str = "",
                     fidelity: str = "incompressible", method: Optional[str] = None,
                     chain_length: int = 8) -> Transmissibility:
    """Steady-state transmissibility of ``vehicle`` (a roll-plane ``Config`` or a
    ``FullVehicle``) at each frequency [Hz] under a harmonic road input of ``amplitude`` [m]
    at every tyre in the pattern of ``mode``: roll plane "bounce" (in phase) or "roll" (out
    of phase); full vehicle "heave", "roll", "pitch" or "warp" (see :class:`Transmissibility`).
    The sorted frequencies run in chains of ``chain_length``, each from the steady state of
    the one before (the first of a chain, and one after a failure, from rest), until the
    mode's body and axle amplitudes over ``5`` consecutive cycles agree within ``tolerance``; frequencies run in parallel C++ threads
    (all cores by default) with the GIL released. Raises SimulationError naming any
    frequency that failed or did not settle; Ctrl-C cancels the sweep promptly. ``fidelity``:
    the thesis' "incompressible" model or the "compressible" one; ``method``: as for
    hl.simulate ("tsit5", "dopri5", "rodas5p", "adams", "bdf"; default None: tsit5, rodas5p when
    compressible); ``progress``: a bar (True), none (False) or, by default, one only when
    stderr is a terminal. ``chain_length=1`` runs every frequency from rest (the defaults
    until issue 17, with ``rtol=1e-8, atol=1e-10``). The defaults are measured
    (docs/performance.md, "Sweeps"): the steady-state ``tolerance``, not the integration, sets
    the accuracy, and continued frequencies at rtol 1e-6 are as close to a tight sweep as
    from-rest ones at 1e-8 (5.7e-4 against 6.5e-4 on the 5 presets) at 2.4x less time."""
    vehicle = _check_vehicle(vehicle)
    f = np.atleast_1d(np.asarray(freqs, dtype=float))
    if f.ndim != 1 or f.size == 0:
        raise ValueError(f"freqs: expected a non-empty 1-D array of frequencies [Hz], got shape {f.shape}")
    bad = np.flatnonzero(~(np.isfinite(f) & (f > 0)))
    if bad.size:
        raise ValueError(f"freqs[{bad[0]}]: expected a finite frequency > 0 Hz, got {f[bad[0]]!r}")
    code = _mode(vehicle, mode)
    settings = _settings(code, amplitude, tolerance, rtol, atol, max_cycles, max_time, samples_per_cycle, fidelity,
                         method, chain_length)
    model = vehicle.model
    name = _name(vehicle)
    control = _core.SweepControl()
    t0 = time.perf_counter()
    results = run_cancellable(lambda: _core.frequency_sweep(model, f.tolist(), settings, int(threads or 0), control),
                              control, total=f.size, desc=f"{label or name} {mode}", unit="freq",
                              progress=progress, name="hydrolink-sweep")
    failed = [(r.frequency, r.error) for r in results if not r.converged]
    if failed:
        listed = "; ".join(f"{fr:g} Hz: {e}" for fr, e in failed[:5])
        sweep_error = SimulationError(f"transmissibility of {name} ({mode}) failed at {len(failed)} "
                                      f"frequencies: {listed}")
        # The attributes every SimulationError has; a sweep has no single time or state.
        sweep_error.t, sweep_error.flag, sweep_error.state = float("nan"), "SWEEP_FAILED", []
        raise sweep_error
    modal = np.array([r.mode_amplitude for r in results])
    ref = _core.response_pattern(model, code, abs(amplitude)).road_reference
    return Transmissibility(freq=f, sprung=modal[:, 0] / ref, unsprung=modal[:, 1] / ref,
                            cycles=np.array([r.cycles for r in results]),
                            converged=np.array([r.converged for r in results]),
                            amplitude=np.array([r.amplitude for r in results]), mode=mode,
                            input_amplitude=float(amplitude), label=label or name,
                            wall_time=time.perf_counter() - t0,
                            rate_amplitude=np.array([r.rate_amplitude for r in results]),
                            strut_velocity=np.array([r.strut_velocity_amplitude for r in results]))


def linear_transmissibility(vehicle: Vehicle, freqs: npt.ArrayLike, mode: str = "bounce") -> Transmissibility:
    """Analytic frequency response of the model linearised at static equilibrium:
    (K - w^2 M + i w C) Q = (B_x + i w B_xd) g (orifices add no linear damping), g the
    mode's road pattern; either vehicle, the modes and ratios of :func:`transmissibility`."""
    vehicle = _check_vehicle(vehicle)
    code = _mode(vehicle, mode)
    model = vehicle.model
    lin = model.linearize(vehicle.gravity_moments if isinstance(vehicle, FullVehicle) else vehicle.gravity_roll_moment)
    m, c, k = lin.mass, lin.damping, lin.stiffness
    bx, bxd = np.asarray(lin.road_displacement), np.asarray(lin.road_rate)
    pat = _core.response_pattern(model, code)
    g = np.asarray(pat.road_gain)
    rows = np.array([pat.body, pat.axles])
    f = np.atleast_1d(np.asarray(freqs, dtype=float))
    amp = np.empty((f.size, rows.shape[1]))
    modal = np.empty((f.size, 2))
    for i, fi in enumerate(f):
        w = 2 * np.pi * fi
        q = np.linalg.solve(k - w * w * m + 1j * w * c, (bx + 1j * w * bxd) @ g)
        amp[i] = np.abs(q)
        modal[i] = np.abs(rows @ q)
    ref = pat.road_reference
    return Transmissibility(freq=f, sprung=modal[:, 0] / ref, unsprung=modal[:, 1] / ref,
                            cycles=np.zeros(f.size, int), converged=np.ones(f.size, bool), amplitude=amp,
                            mode=mode, input_amplitude=1.0, label=f"{_name(vehicle)} (linear)")


@dataclass(frozen=True)
class Peak:
    """A resonance: its frequency and the transmissibility there."""

    frequency: float  #: Hz
    value: float  #: transmissibility at the peak


@dataclass(frozen=True)
class Resonances:
    """The two resonances of a transmissibility curve (:func:`resonances`)."""

    sprung: Peak  #: peak of tr.sprung below `split` Hz
    unsprung: Peak  #: peak of tr.unsprung above `split` Hz


def _peak(f: FloatArray, y: FloatArray, mask: npt.NDArray[np.bool_], what: str) -> Peak:
    idx = np.flatnonzero(mask)
    if idx.size == 0:
        raise ValueError(f"resonances: no frequencies {what}")
    i = idx[np.argmax(y[idx])]
    if i == idx[0] or i == idx[-1] or i == 0 or i == len(f) - 1:
        return Peak(float(f[i]), float(y[i]))  # on the edge of the band: no bracket to refine
    # Near a resonance 1/|T|^2 is close to a parabola in f^2 (exact for one degree of
    # freedom): fit it through the largest sample and its neighbours (uneven grids allowed).
    x = f[i - 1:i + 2] ** 2
    u = 1.0 / np.asarray(y[i - 1:i + 2], float) ** 2
    a, b, c = np.polyfit(x, u, 2)
    if a <= 0:
        return Peak(float(f[i]), float(y[i]))
    xv = float(np.clip(-b / (2 * a), x[0], x[2]))
    uv = a * xv**2 + b * xv + c
    if uv <= 0:
        return Peak(float(f[i]), float(y[i]))
    return Peak(float(np.sqrt(xv)), float(1.0 / np.sqrt(uv)))


def resonances(tr: Transmissibility, split: float = 2.0) -> Resonances:
    """Sprung-mass peak (below ``split`` Hz) and wheel-hop peak of the unsprung curve
    (above it), each refined between grid points: 1/T^2 against f^2 through the largest
    sample and its neighbours is a parabola whose vertex is the peak."""
    f = np.asarray(tr.freq, float)
    return Resonances(sprung=_peak(f, np.asarray(tr.sprung, float), f < split, f"below {split} Hz"),
                      unsprung=_peak(f, np.asarray(tr.unsprung, float), f > split, f"above {split} Hz"))
