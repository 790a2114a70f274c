"""Static and linear analysis (thesis Ch. 3; Tables 3.3, 4.1-4.3). Not a hot loop: Python
on top of the C++ strut model, which supplies forces and their exact derivatives."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Dict, NamedTuple, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

from .. import _core
from .._typing import FloatArray
from ..full_vehicle import FullVehicle
from ..config import Config
from .modes import modes


def _relative_kinematics(half_tracks: Tuple[float, float]) -> FloatArray:
    """z = R [x, phi]: an axle's strut deflections from relative heave x and roll phi, the
    struts at (l_l, l_r) (eq 3.24)."""
    ll, lr = half_tracks
    return np.array([[1.0, -ll], [1.0, lr]])


def _relative_stiffness(cfg: Config, z: npt.ArrayLike) -> Tuple[FloatArray, FloatArray]:
    """Generalised suspension forces (N_u struts) and stiffness in (x, phi) at deflection z
    from design height: the gas springs only (no bar)."""
    st = cfg.model.strut_state(np.asarray(z, np.float64), [0.0, 0.0])
    r = _relative_kinematics(cfg.side("strut_half_track"))
    kz = -cfg.struts_per_side * np.asarray(st.dforce_dz)  # eqs (3.13)-(3.15), all struts
    return cfg.struts_per_side * np.asarray(st.force, np.float64), r.T @ kz @ r


@dataclass(frozen=True)
class StaticProperties:
    """Table 3.3, at design ride height."""

    load_capacity: float  #: N, load carried at design height (eqs 3.1, 3.2)
    load_capacity_mass: float  #: kg, the same over g
    suspension_rate: float  #: N/m, pure bounce z_l = z_r (eqs 3.21, 3.22)
    static_deflection: float  #: m, effective: load / rate (eqs 3.8, 3.18)
    roll_stiffness: float  #: N m/rad, heave free, bar included (eqs 3.30, 3.32, 3.40)
    roll_stiffness_amplification: float  #: -, roll stiffness / (rate l_l l_r) (eqs 3.32, 3.42)


def _at_design(model: _core.VehicleModel, first: int, half_tracks: Tuple[float, float], units: int, bar: float,
               gravity: float) -> StaticProperties:
    """Table 3.3's properties of the axle whose stations are ``first`` and ``first + 1``, at
    design ride height with every other station held there: the gas springs' forces and
    stiffness (N_u ``units`` struts a station) in the axle's relative heave and roll."""
    ns = len(model.equilibrium.deflection)
    st = model.strut_state(np.zeros(ns), np.zeros(ns))
    pair = [first, first + 1]
    ll, lr = half_tracks
    r = _relative_kinematics(half_tracks)
    kz = -units * np.asarray(st.dforce_dz)[np.ix_(pair, pair)]  # eqs (3.13)-(3.15), all struts
    k = r.T @ kz @ r
    load = float(units * np.asarray(st.force, np.float64)[pair].sum())
    rate = float(k[0, 0])
    roll = float(k[1, 1] - k[0, 1] ** 2 / k[0, 0]) + bar
    return StaticProperties(load_capacity=load, load_capacity_mass=load / gravity, suspension_rate=rate,
                            static_deflection=load / rate, roll_stiffness=roll,
                            roll_stiffness_amplification=roll / (rate * ll * lr))


@overload
def static_properties(vehicle: Config) -> StaticProperties: ...


@overload
def static_properties(vehicle: FullVehicle) -> Dict[str, StaticProperties]: ...


def static_properties(vehicle: Union[Config, FullVehicle]) -> Union[StaticProperties, Dict[str, StaticProperties]]:
    """Table 3.3's properties at design ride height: of the roll plane, or of each axle of a
    full vehicle ({axle name: properties}, every other station held at design height, the
    axle's own bar in its roll stiffness)."""
    if isinstance(vehicle, FullVehicle):
        d = vehicle.to_design().vehicle
        gravity = float(vehicle.get("environment.gravity"))  # type: ignore[arg-type]
        return {name: _at_design(vehicle.model, 2 * a, (ax.strut_half_track[0], ax.strut_half_track[1]),
                                 ax.struts_per_station, ax.anti_roll_stiffness, gravity)
                for a, (name, ax) in enumerate(zip(vehicle.axle_names, d.axles))}
    if not isinstance(vehicle, Config):
        raise ValueError(f"vehicle: expected a hydrolink vehicle (hl.preset(...), hl.load_vehicle(...)), got "
                         f"{type(vehicle).__name__}")
    return _at_design(vehicle.model, 0, vehicle.side("strut_half_track"), vehicle.struts_per_side,
                      vehicle.anti_roll_stiffness, vehicle.gravity)


@dataclass(frozen=True)
class StaticEquilibrium:
    """The vehicle at rest under its own weight (eqs 2.5-2.8, 2.34-2.36), per strut unit."""

    load: Tuple[float, float]  #: N per strut, w_l, w_r (eq 2.6)
    deflection: Tuple[float, float]  #: m from design height, extension > 0
    p1: Tuple[float, float]  #: Pa abs, chamber I (atmospheric when vented)
    p2: Tuple[float, float]  #: Pa abs, chamber II
    p3: Tuple[float, float]  #: Pa abs, the strut's accumulator
    gas_volume: Tuple[float, ...]  #: m^3 per circuit


def static_equilibrium(cfg: Config) -> StaticEquilibrium:
    """The static equilibrium the compiled model solved when ``cfg`` was built."""
    e = cfg.model.equilibrium

    def pair(values: list[float]) -> Tuple[float, float]:
        return (values[0], values[1])

    return StaticEquilibrium(pair(e.load), pair(e.deflection), pair(e.p1), pair(e.p2), pair(e.p3),
                             tuple(e.gas_volume))


@dataclass(frozen=True)
class NaturalFrequencies:
    """Undamped natural frequencies [Hz] of the linearised model (reading notes item 6)."""

    bounce_sprung: float  #: Hz, body bounce
    bounce_unsprung: float  #: Hz, axle hop
    roll_sprung: float  #: Hz, body roll
    roll_unsprung: float  #: Hz, axle roll

    def damped(self, zeta: float = 0.2) -> NaturalFrequencies:
        """f sqrt(1 - zeta^2), ``zeta`` in [0, 1): Table 4.3's "computed" row uses zeta = 0.2."""
        if not 0.0 <= zeta < 1.0:
            raise ValueError(f"zeta: expected in [0, 1), got {zeta!r}")
        s = np.sqrt(1.0 - zeta**2)
        return NaturalFrequencies(float(s * self.bounce_sprung), float(s * self.bounce_unsprung),
                                  float(s * self.roll_sprung), float(s * self.roll_unsprung))


def natural_frequencies(cfg: Config, gravity_roll_moment: bool = False) -> NaturalFrequencies:
    """The four undamped frequencies, each mode classed as bounce or roll by where its
    kinetic energy lies (translation vs rotation) and as sprung or unsprung by order.
    Without the gravity roll term by default, as the thesis' bracketed values."""
    found = modes(cfg, damped=False, gravity_roll_moment=gravity_roll_moment)
    m = np.diag(np.asarray(cfg.model.linearize(gravity_roll_moment).mass))
    e = [(mode.frequency, m * mode.shape**2) for mode in found]  # kinetic energy by coordinate
    bounce = [fi for fi, col in e if col[0] + col[2] >= col[1] + col[3]]
    roll = [fi for fi, col in e if col[0] + col[2] < col[1] + col[3]]
    if len(bounce) != 2 or len(roll) != 2:
        raise ValueError(f"{cfg.name}: modes do not separate into bounce and roll pairs")
    return NaturalFrequencies(float(bounce[0]), float(bounce[1]), float(roll[0]), float(roll[1]))


# -- characteristic curves (Figs 3.5-3.8) ---------------------------------------------------

def suspension_rate_curve(cfg: Config, deflection: npt.ArrayLike) -> FloatArray:
    """Bounce suspension rate [N/m] vs strut deflection z_l = z_r from design height (Fig 3.5)."""
    return np.array([_relative_stiffness(cfg, (z, z))[1][0, 0] for z in np.asarray(deflection, float)])


class RollStiffnessCurve(NamedTuple):
    """Roll stiffness [N m/rad] and the heave [m] that balances the load, per roll angle."""

    stiffness: FloatArray
    heave: FloatArray


def roll_stiffness_curve(cfg: Config, roll_angle: npt.ArrayLike, tol: float = 1e-12) -> RollStiffnessCurve:
    """Roll stiffness [N m/rad] vs relative roll angle phi [rad], the heave x solved from
    vertical equilibrium at each angle (eqs 3.26-3.29, 3.36-3.39; Fig 3.6).
    Returns (stiffness, heave)."""
    r = _relative_kinematics(cfg.side("strut_half_track"))
    load = _relative_stiffness(cfg, (0.0, 0.0))[0].sum()
    out_k: list[float] = []
    out_x: list[float] = []
    x = 0.0
    for phi in np.asarray(roll_angle, float):
        for _ in range(50):  # Newton on total force = design load (eqs 3.27, 3.37)
            force, k = _relative_stiffness(cfg, r @ (x, phi))
            res = force.sum() - load
            if abs(res) <= tol * load:
                break
            x += float(res / k[0, 0])
        else:
            raise ValueError(f"roll_stiffness_curve: no heave balances the load at phi = {phi!r} rad")
        out_k.append(float(k[1, 1] - k[0, 1] ** 2 / k[0, 0]) + cfg.anti_roll_stiffness)
        out_x.append(x)
    return RollStiffnessCurve(np.array(out_k), np.array(out_x))


def damping_force_curve(cfg: Config, velocity: npt.ArrayLike, mode: str = "bounce") -> FloatArray:
    """Damping force [N] of one left strut vs its velocity ż_l at design height (Figs 3.7,
    3.8): "bounce" moves both struts alike, "roll" the right one opposite. Positive when it
    resists (eqs 3.44, 3.47, 3.48)."""
    if mode not in ("bounce", "roll"):
        raise ValueError(f"mode: expected 'bounce' or 'roll', got {mode!r}")
    sign = 1.0 if mode == "bounce" else -1.0
    f0 = cfg.model.strut_state([0.0, 0.0], [0.0, 0.0]).force[0]
    return np.array([-(cfg.model.strut_state([0.0, 0.0], [v, sign * v]).force[0] - f0)
                     for v in np.asarray(velocity, float)])


@dataclass(frozen=True)
class DamperCharacteristic:
    """One (left) strut's damper against its velocity at design height (Figs 5.1, 5.2,
    5.5, 5.6): force [N] (positive resisting), pressure drop abs(p_23) [Pa], open area [m^2],
    stage, and the damping parameter alpha = f / (c_c z') of eq (5.4)."""

    velocity: FloatArray  #: m/s, of the left strut
    force: FloatArray  #: N, positive resisting
    pressure: FloatArray  #: Pa, abs(p_23) across the damper
    area: FloatArray  #: m^2, open area
    stage: npt.NDArray[np.int_]  #: 1, 2 or 3 (Sec. 5.2)
    alpha: FloatArray  #: -, f / (c_c z'), 0 at rest
    critical_damping: float  #: N s/m, c_c = 2 sqrt(k m) of one strut and its share of the body


def damper_characteristic(cfg: Config, velocity: npt.ArrayLike, mode: str = "roll") -> DamperCharacteristic:
    """``mode``: "roll" moves the right strut opposite to the left (the thesis' reference
    for the multi-stage presets), "bounce" alike. c_c uses one strut's bounce rate at design
    height and its share m_s / (2 N_u) of the sprung mass (our reading of eq 5.4)."""
    if mode not in ("bounce", "roll"):
        raise ValueError(f"mode: expected 'bounce' or 'roll', got {mode!r}")
    v = np.asarray(velocity, float)
    sign = 1.0 if mode == "bounce" else -1.0
    f0 = cfg.model.strut_state([0.0, 0.0], [0.0, 0.0]).force[0]
    n = 2 * cfg.struts_per_side
    cc = 2.0 * np.sqrt(static_properties(cfg).suspension_rate / n * cfg.sprung_mass / n)
    out: dict[str, list[float]] = {k: [] for k in ("force", "pressure", "area", "stage")}
    for vi in v:
        st = cfg.model.strut_state([0.0, 0.0], [vi, sign * vi])
        out["force"].append(-(st.force[0] - f0))
        out["pressure"].append(abs(st.damper_pressure[0]))
        out["area"].append(st.damper_area[0])
        out["stage"].append(st.damper_stage[0])
    force = np.array(out["force"])
    with np.errstate(divide="ignore", invalid="ignore"):
        alpha = np.where(v != 0.0, force / (cc * v), 0.0)
    return DamperCharacteristic(v, force, np.array(out["pressure"]), np.array(out["area"]),
                                np.array(out["stage"], int), alpha, float(cc))
