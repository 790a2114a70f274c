"""The full vehicle's manoeuvres by name (braking, acceleration, turn, lane-change,
combined, twist, bump, random) and measured ones from files (:func:`road_file`,
:func:`manoeuvre_file`): the inputs :func:`hydrolink.simulate` takes, used by
scenarios/full_vehicle.py (through hydrolink.thesis.layouts) and ``hydrolink run``."""

from __future__ import annotations

from pathlib import Path
from typing import Mapping, Optional, Tuple, TypedDict, Union

import numpy as np

from . import excitation
from ._typing import PathLike
from .analysis import roads
from .analysis.road_files import checked_speed
from .config import Config, G
from .full_vehicle import FullVehicle
from .manoeuvre_files import manoeuvre_from_csv


class ManoeuvreInputs(TypedDict, total=False):
    """The inputs of a manoeuvre, as :func:`hydrolink.simulate` takes them."""

    road: excitation.RoadInput
    rear_road: excitation.RoadInput
    lateral: excitation.AccelerationInput
    longitudinal: excitation.AccelerationInput
    speed: float


def manoeuvre(name: str, speed: float = 20.0, seed: int = 1,
              duration: Optional[float] = None) -> Tuple[ManoeuvreInputs, float]:
    """name -> (simulate keyword arguments, t_end): the manoeuvres of the issue."""
    if name == "braking":  # 0.3 g, rounded step
        return dict(longitudinal=excitation.rounded_step_acceleration(-0.3 * G, 4.0, 0.5)), duration or 6.0
    if name == "acceleration":
        return dict(longitudinal=excitation.rounded_step_acceleration(0.15 * G, 4.0, 0.5)), duration or 6.0
    if name == "turn":  # steady turn at 2.5 m/s^2 (Fig 4.1's rounded step)
        return dict(lateral=excitation.rounded_step_acceleration(2.5, 4.0, 0.5)), duration or 8.0
    if name == "lane-change":
        return dict(lateral=excitation.lane_change(start=0.5)), duration or 8.0
    if name == "combined":  # braking in a turn
        return dict(lateral=excitation.rounded_step_acceleration(2.5, 4.0, 0.5),
                    longitudinal=excitation.rounded_step_acceleration(-0.3 * G, 4.0, 2.0)), duration or 8.0
    if name == "twist":  # warp: FL and RR up, FR and RL down, 0.05 m rounded steps
        return dict(road=excitation.rounded_step(0.05, 30.0, 0.5, "left") + excitation.rounded_step(-0.05, 30.0, 0.5, "right"),
                    rear_road=excitation.rounded_step(-0.05, 30.0, 0.5, "left") + excitation.rounded_step(0.05, 30.0, 0.5, "right")), \
            duration or 4.0
    if name == "bump":  # a 0.05 m half-sine under the left wheels, the rear after wheelbase / speed
        return dict(road=excitation.half_sine(0.05, 0.2, 0.5, "left"), speed=speed), duration or 4.0
    if name == "random":  # asphalt road (Table 5.1), two correlated tracks, rear delayed
        d = duration or 30.0
        t, left, right = roads.two_track_profile("asphalt", speed, d + 1.0, 1e-3, seed=seed, tracks="correlated")
        return dict(road=excitation.sampled_road(t, left, right), speed=speed), d
    raise ValueError(f"manoeuvre: expected one of {', '.join(map(repr, MANOEUVRES))}, got {name!r}")


MANOEUVRES = ("braking", "acceleration", "turn", "lane-change", "combined", "twist", "bump", "random")




def _tyre_offsets(vehicle: Union[Config, FullVehicle]) -> Tuple[Tuple[float, float], Tuple[float, float]]:
    """OpenCRG lateral offsets (v_left, v_right) [m] of the front and rear wheel tracks: the
    tyres' half tracks, left positive (a roll-plane vehicle: its one axle twice; more than two
    axles: the axles behind the first on the last axle's tracks)."""
    if isinstance(vehicle, Config):
        left, right = vehicle.to_design().vehicle.tyre_half_track
        return (left, -right), (left, -right)
    axles = vehicle.to_design().vehicle.axles
    (fl, fr), (rl, rr) = tuple(axles[0].tyre_half_track), tuple(axles[-1].tyre_half_track)
    return (fl, -fr), (rl, -rr)


def road_file(path: PathLike, vehicle: Union[Config, FullVehicle], speed: Optional[float] = 20.0,
              units: Optional[Mapping[str, str]] = None,
              increment: Optional[float] = None) -> Tuple[ManoeuvreInputs, float]:
    """A measured road driven at ``speed`` [m/s] -> (inputs, t_end), as :func:`manoeuvre`.

    ``path``: an OpenCRG surface (``.crg``: each axle's wheel tracks sampled at the
    vehicle's tyre half tracks, every ``increment`` m) or else a CSV road profile
    (hl.roads.load_csv; ``units`` for the columns the header gives none). A distance
    profile is met at ``speed``; on a full vehicle each axle behind meets the road its
    distance behind the front axle / ``speed`` later (a time record too). t_end: when the front wheels reach the
    record's end. A roll-plane vehicle takes a time record without a speed (``speed=None``)."""
    p = Path(path)
    offsets = _tyre_offsets(vehicle)
    if p.suffix.lower() == ".crg":
        if units:
            raise ValueError(f"units: an OpenCRG file carries its own units ({p}); expected None, got {dict(units)!r}")
        front = roads.load_crg(p, offsets[0], increment)
    else:
        if increment is not None:
            raise ValueError(f"increment: samples the OpenCRG surfaces only, not the CSV {p}; expected None, "
                             f"got {increment!r}")
        front = roads.load_csv(p, units)
    full = isinstance(vehicle, FullVehicle)
    if front.kind == "distance" or full:
        speed = checked_speed(speed, f"{p} is a {front.kind} profile"
                                    + (" met by a full vehicle (the rear axle's delay)" if full else ""))
    times = front.times(speed if front.kind == "distance" else None)
    inputs: ManoeuvreInputs = dict(road=excitation.sampled_road(times, front.left, front.right))
    if isinstance(vehicle, FullVehicle):
        assert speed is not None
        if p.suffix.lower() == ".crg" and offsets[1] != offsets[0]:
            # the axles behind run on the rear tracks, the second axle its distance / speed
            # later (simulate delays the axles behind it from there); before that they
            # stand on the first cross section, as simulate holds a delayed road
            rear = roads.load_crg(p, offsets[1], increment)
            t_rear = np.concatenate(([0.0], rear.times(speed) + vehicle.axle_distances()[1] / speed))
            inputs["rear_road"] = excitation.sampled_road(t_rear, np.r_[rear.left[0], rear.left],
                                                          np.r_[rear.right[0], rear.right])
        inputs["speed"] = speed  # simulate delays each axle's road by its distance / speed
    return inputs, float(times[-1])


def manoeuvre_file(path: PathLike, units: Optional[Mapping[str, str]] = None) -> Tuple[ManoeuvreInputs, float]:
    """A recorded a_x(t) and/or a_y(t) CSV (hl.manoeuvre_from_csv) -> (inputs, t_end), as
    :func:`manoeuvre`: t_end is the record's last time."""
    m = manoeuvre_from_csv(path, units)
    inputs: ManoeuvreInputs = {}
    if m.longitudinal is not None:
        inputs["longitudinal"] = m.longitudinal
    if m.lateral is not None:
        inputs["lateral"] = m.lateral
    spans = [span for x in inputs.values() if (span := excitation.time_span(x)) is not None]
    return inputs, max(s[1] for s in spans)
