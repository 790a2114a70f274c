"""Modes of the linearised state-space model at static equilibrium, at either fidelity:
the eigenvalues of the analytic Jacobian df/dy at rest. For the compressible model they
include the hydraulic modes the thesis' model cannot have (oil column in the pipes against
the chambers' compliance); each mode is classed by where its (scaled) eigenvector lives."""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional

import numpy as np

from ..compressible import fidelity_code
from ..config import Config

_MECHANICAL = ("x_s", "theta_s", "x_u", "theta_u", "xd_s", "thetad_s", "xd_u", "thetad_u")


@dataclass(frozen=True)
class LinearMode:
    """One eigenvalue of the model linearised at rest, with where its eigenvector lies."""

    frequency: float  #: Hz, damped natural frequency abs(Im lambda) / 2 pi (0 for a real mode)
    damping_ratio: float  #: -, -Re lambda / abs(lambda)
    time_constant: float  #: s, 1 / abs(Re lambda)
    kind: str  #: "mechanical" or "hydraulic": where most of the scaled eigenvector is
    dominant: str  #: the state with the largest scaled share
    eigenvalue: complex  #: 1/s


def linear_modes(cfg: Config, fidelity: str = "compressible", gravity_roll_moment: Optional[bool] = None) -> List[LinearMode]:
    """Oscillatory modes (by frequency) then real ones (slowest first) of the model
    linearised at rest. Zero eigenvalues are left out: in the compressible model each
    closed circuit's fluid mass is conserved, one zero eigenvalue a circuit, not a mode.
    ``gravity_roll_moment``: None keeps the configuration's switch."""
    if not isinstance(cfg, Config):
        raise ValueError(f"cfg: expected a hydrolink Config, got {type(cfg).__name__}")
    fid = fidelity_code(fidelity)
    if gravity_roll_moment is not None and gravity_roll_moment != cfg.gravity_roll_moment:
        cfg = cfg.replace(gravity_roll_moment=bool(gravity_roll_moment))
    model = cfg.model
    y0 = model.rest_state(fid)
    jac = np.asarray(model.jacobian(fid, y0))
    names = list(_MECHANICAL) + (list(model.hydraulic_state_names) if fidelity == "compressible" else [])
    # Scale states to comparable units before reading eigenvectors: m, rad; m^3 and m^3/s / 1e-2,
    # K / 1e3, m^2 / 1e-4; Pa / 1e10, about beta / column length (1.5e9 Pa / 0.15 m): the
    # pressure a metre of strut travel makes, so that pressures do not swamp the mechanical share.
    scale = np.ones(len(names))
    if fidelity == "compressible":
        for i, n in enumerate(names[8:], start=8):
            scale[i] = 1e10 if n.startswith("p[") else (1e-2 if n.startswith(("V_gas", "Q[")) else
                                                        (1e3 if n.startswith("T_gas") else 1e-4))
    lam, vec = np.linalg.eig(jac)
    out = []
    floor = 1e-9 * np.abs(lam).max()
    for k in range(lam.size):
        if lam[k].imag < 0 or abs(lam[k]) <= floor:
            continue  # one of each conjugate pair; no conserved quantities
        v = np.abs(vec[:, k]) / scale
        share = v**2 / np.sum(v**2)
        kind = "mechanical" if share[:8].sum() >= 0.5 else "hydraulic"
        mag = abs(lam[k])
        out.append(LinearMode(frequency=abs(lam[k].imag) / (2 * np.pi), damping_ratio=-lam[k].real / mag if mag else 0.0,
                              time_constant=1.0 / abs(lam[k].real) if lam[k].real else np.inf, kind=kind,
                              dominant=names[int(np.argmax(share))], eigenvalue=complex(lam[k])))
    return sorted(out, key=lambda m: (m.frequency == 0.0, m.frequency, -m.time_constant))
