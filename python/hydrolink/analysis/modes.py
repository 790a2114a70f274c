"""The modes of any vehicle (roll plane or full, either fidelity), linearised at static
equilibrium: the eigenvalues of the analytic Jacobian df/dy at rest (damped, with the
orifices' linear damping and, compressible, the hydraulic modes the thesis' model cannot
have: oil column in the pipes against the chambers' compliance), or of M^-1 K (undamped,
the thesis' natural frequencies). Each mode is classed by where its (scaled) eigenvector
lives and carries its shape over the vehicle's coordinates."""

from __future__ import annotations

from dataclasses import dataclass
from typing import List, Optional, Union

import numpy as np

from ..compressible import fidelity_code
from ..config import Config
from ..full_vehicle import FullVehicle

Vehicle = Union[Config, FullVehicle]


@dataclass(frozen=True)
class Mode:
    """One mode of the vehicle linearised at rest."""

    frequency: float  #: Hz, damped natural frequency abs(Im lambda) / 2 pi (0 for a real mode)
    damping_ratio: float  #: -, -Re lambda / abs(lambda) (0 undamped)
    time_constant: float  #: s, 1 / abs(Re lambda) (inf undamped)
    kind: str  #: "mechanical" or "hydraulic": where most of the scaled eigenvector is
    dominant: str  #: the state (damped) or coordinate (undamped: by kinetic energy) with the largest share
    eigenvalue: complex  #: 1/s (undamped: i omega)
    #: the shape over the vehicle's coordinates (``vehicle.coordinates``): the eigenvector's
    #: displacement part, largest entry 1 (damped, complex); mass-normalised (undamped, real)
    shape: np.ndarray


def _with_gravity(vehicle: Vehicle, gravity_roll_moment: Optional[bool]) -> Vehicle:
    if gravity_roll_moment is None or gravity_roll_moment == vehicle.get("environment.gravity_moments"):
        return vehicle
    return vehicle.replace({"environment.gravity_moments": bool(gravity_roll_moment)})


def modes(vehicle: Vehicle, fidelity: str = "incompressible", *, damped: bool = True,
          gravity_roll_moment: Optional[bool] = None) -> List[Mode]:
    """The modes of ``vehicle`` (hl.preset(...), hl.load_vehicle(...): any number of axles)
    linearised at rest. ``damped``: the eigenvalues of the state-space Jacobian, oscillatory
    modes by frequency then real ones (slowest first); zero eigenvalues are left out (in the
    compressible model each closed circuit's fluid mass is conserved: one zero eigenvalue a
    circuit, not a mode). ``damped=False``: the undamped modes of M qdd + K q = 0 (the
    incompressible fidelity's), ascending; ValueError if K is not positive definite.
    ``gravity_roll_moment``: None keeps the vehicle's switch (environment.gravity_moments)."""
    if not isinstance(vehicle, (Config, FullVehicle)):
        raise ValueError(f"vehicle: expected a hydrolink vehicle (hl.preset(...), hl.load_vehicle(...)), got "
                         f"{type(vehicle).__name__}")
    fid = fidelity_code(fidelity)
    names = vehicle.coordinates
    if not damped:
        if fidelity != "incompressible":
            raise ValueError(f"fidelity: the undamped modes are the incompressible model's M and K; expected "
                             f"'incompressible' with damped=False, got {fidelity!r}")
        # K with or without the gravity moments' m g h terms, about the vehicle's own rest
        gravity = vehicle.get("environment.gravity_moments") if gravity_roll_moment is None else gravity_roll_moment
        lin = vehicle.model.linearize(bool(gravity))
        m, k = np.asarray(lin.mass), np.asarray(lin.stiffness)
        mi = np.diag(1.0 / np.sqrt(np.diag(m)))
        w2, v = np.linalg.eigh(mi @ k @ mi)  # symmetric: M is diagonal, K symmetric
        if np.any(w2 <= 0.0):
            label = vehicle.label if isinstance(vehicle, FullVehicle) else vehicle.name
            raise ValueError(f"{label}: the linearised model is not stable (eigenvalues {w2})")
        shapes = mi @ v
        energy = np.diag(m)[:, None] * shapes**2
        return [Mode(frequency=float(np.sqrt(w2[i]) / (2 * np.pi)), damping_ratio=0.0, time_constant=np.inf,
                     kind="mechanical", dominant=names[int(np.argmax(energy[:, i]))],
                     eigenvalue=complex(0.0, float(np.sqrt(w2[i]))), shape=shapes[:, i])
                for i in range(w2.size)]
    model = _with_gravity(vehicle, gravity_roll_moment).model
    y0 = model.rest_state(fid)
    jac = np.asarray(model.jacobian(fid, y0))
    nq = len(names)
    states = list(names) + [f"{n}_dot" for n in names]
    states += list(model.hydraulic_state_names) if fidelity == "compressible" else []
    # Scale states to comparable units before reading eigenvectors: m, rad; m^3 and m^3/s / 1e-2,
    # K / 1e3, m^2 / 1e-4; Pa / 1e10, about beta / column length (1.5e9 Pa / 0.15 m): the
    # pressure a metre of strut travel makes, so that pressures do not swamp the mechanical share.
    scale = np.ones(len(states))
    for i, n in enumerate(states[2 * nq:], start=2 * nq):
        scale[i] = 1e10 if n.startswith("p[") else (1e-2 if n.startswith(("V_gas", "Q[")) else
                                                    (1e3 if n.startswith("T_gas") else 1e-4))
    lam, vec = np.linalg.eig(jac)
    out = []
    floor = 1e-9 * np.abs(lam).max()
    for j in range(lam.size):
        if lam[j].imag < 0 or abs(lam[j]) <= floor:
            continue  # one of each conjugate pair; no conserved quantities
        v = np.abs(vec[:, j]) / scale
        share = v**2 / np.sum(v**2)
        kind = "mechanical" if share[: 2 * nq].sum() >= 0.5 else "hydraulic"
        mag = abs(lam[j])
        q = vec[:nq, j]
        big = q[int(np.argmax(np.abs(q)))]
        shape: np.ndarray = q / big if abs(big) > 0 else q
        out.append(Mode(frequency=abs(lam[j].imag) / (2 * np.pi), damping_ratio=-lam[j].real / mag if mag else 0.0,
                        time_constant=1.0 / abs(lam[j].real) if lam[j].real else np.inf, kind=kind,
                        dominant=states[int(np.argmax(share))], eigenvalue=complex(lam[j]), shape=shape))
    return sorted(out, key=lambda m: (m.frequency == 0.0, m.frequency, -m.time_constant))

