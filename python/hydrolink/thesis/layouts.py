"""Studies of the full vehicle's hydraulic layouts (unconnected, roll-, pitch-, X-coupled):
manoeuvres, the comparison table of docs/layouts.md, and the payload step with
self-levelling. Used by scenarios/full_vehicle.py, full_vehicle_layouts.py and
self_levelling.py."""

from __future__ import annotations

from typing import Dict, Optional, Tuple, TypedDict

import numpy as np

from .. import _core, excitation
from .._typing import FloatArray
from ..compressible import fidelity_code
from ..analysis import roads
from ..config import G
from .presets import preset
from ..full_vehicle import FullResult, FullVehicle, mode_properties
from ..simulation import simulate
from ..manoeuvres import MANOEUVRES as MANOEUVRES, ManoeuvreInputs as ManoeuvreInputs, manoeuvre as manoeuvre
from ..analysis.metrics import weighted_rms
from ..validity import collecting

#: The four layouts on the thesis bus: the thesis' unconnected struts, and IC-3's struts
#: (A_1 > 0) in each interconnected layout.
LAYOUT_VEHICLES = {"unconnected": ("unconnected", "unconnected"), "roll": ("IC-3", "roll"),
                   "pitch": ("IC-3", "pitch"), "x": ("IC-3", "x")}
#: Seats for the ride metrics, (x forward, y right) from the c.g. [m]: the driver ahead of
#: the front axle, a passenger over the rear axle by the window.
SEATS = {"driver": (4.0, -0.6), "passenger": (-3.0, 0.9)}


class LayoutRow(TypedDict):
    """One layout's numbers in docs/layouts.md's table (:func:`comparison`)."""

    props: Dict[str, Dict[str, float]]  #: mode_properties(): per mode, stiffness and damping
    roll: float  #: rad, steady body roll in the 2.5 m/s^2 turn
    pitch: float  #: rad, steady body pitch braking at 0.3 g
    rms_driver: float  #: m/s^2, Wk-weighted RMS vertical acceleration at the driver's seat, random road
    rms_passenger: float  #: m/s^2, the same at the passenger's seat
    tyre_rms: float  #: N, the largest station's RMS dynamic tyre force, random road
    steps: int  #: solver steps of the random-road run
    wall: float  #: s, its wall time


def vehicle(layout: str) -> FullVehicle:
    """The thesis bus in ``layout`` (a key of :data:`LAYOUT_VEHICLES`)."""
    base, lay = LAYOUT_VEHICLES[layout]
    return FullVehicle.from_roll_plane(preset(base), layout=lay)


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def run(layout: str, name: str, fidelity: str = "incompressible", dt: float = 2e-3, speed: float = 20.0,
        seed: int = 1, duration: Optional[float] = None) -> FullResult:
    """One manoeuvre of :data:`MANOEUVRES` (:func:`manoeuvre`) on ``layout``'s vehicle."""
    inputs, t_end = manoeuvre(name, speed=speed, seed=seed, duration=duration)
    return simulate(vehicle(layout), t_end=t_end, dt=dt if name != "random" else 1e-3, fidelity=fidelity, **inputs)


def seat_rms(res: FullResult, skip: float = 2.0) -> Dict[str, float]:
    """ISO 2631 Wk-weighted RMS vertical acceleration [m/s^2] at each seat."""
    fs = 1.0 / (res.t[1] - res.t[0])
    sel = res.t >= skip
    return {seat: weighted_rms(res.acceleration_at(x, y)[sel], fs, "Wk") for seat, (x, y) in SEATS.items()}


def comparison(progress: bool = False) -> Dict[str, LayoutRow]:
    """layout -> the numbers of docs/layouts.md's table."""
    rows: Dict[str, LayoutRow] = {}
    for layout in LAYOUT_VEHICLES:
        v = vehicle(layout)
        props = mode_properties(v)
        turn = run(layout, "turn")
        brake = run(layout, "braking")
        road = run(layout, "random")
        rms = seat_rms(road)
        tyre = float(np.sqrt(np.mean(road.tyre_force[road.t >= 2.0] ** 2, axis=0)).max())
        rows[layout] = LayoutRow(props=props, roll=float(turn.roll[-1]), pitch=float(brake.pitch[-1]),
                            rms_driver=rms["driver"], rms_passenger=rms["passenger"], tyre_rms=tyre,
                            steps=road.stats["steps"], wall=road.stats["wall_time"])
        if progress:
            print(f"  {layout}: done")
    return rows


@collecting()  # the thesis' reading on purpose: findings stay on res.warnings
def payload_step(layout: str = "roll", payload: float = 0.3, x: float = -1.5, levelling: float = 2.0,
                 t_end: float = 20.0, dt: float = 0.01) -> Dict[str, FullResult]:
    """Add ``payload`` (a fraction of the body mass) ``x`` [m] from the c.g. at t = 0 to a
    vehicle at rest, without and with self-levelling (time constant ``levelling`` [s]). The
    loaded vehicle's c.g. moves; the run starts from the unloaded equilibrium position."""
    base = vehicle(layout)
    v0 = base.to_design().vehicle
    m0, a0 = v0.body_mass, v0.cg_to_front
    dm = payload * m0
    xc = dm * x / (m0 + dm)  # the new c.g., forward of the old one (x < 0: it moves back)
    a = a0 - xc              # so the front axle is further ahead of it
    inertia = v0.pitch_inertia + m0 * xc**2 + dm * (x - xc) ** 2
    out: Dict[str, FullResult] = {}
    for tag, tau in (("no levelling", 0.0), (f"levelling tau {levelling:g} s", levelling)):
        loaded = base.replace(body_mass=m0 + dm, cg_to_front=a, pitch_inertia=inertia, levelling_time_constant=tau,
                              name=f"{base.label}-{'levelled' if tau else 'passive'}")
        q0 = np.asarray(base.model.equilibrium.q) - np.asarray(loaded.model.equilibrium.q)
        # q is measured from the design position (every strut at design height, body level),
        # the same for both models; only z_b moves with the c.g., by (a - a0) phi ~ 1e-6 m here.
        y0 = np.zeros(loaded.model.state_size(fidelity_code("incompressible")))
        y0[:7] = q0
        out[tag] = simulate(loaded, t_end=t_end, dt=dt, y0=y0, method="bdf")
    return out


def height_error(res: FullResult) -> FloatArray:
    """(n, 4) each station's deflection from design height [m] (positive = above)."""
    return res.z + np.asarray(res.vehicle.model.equilibrium.deflection, np.float64)
