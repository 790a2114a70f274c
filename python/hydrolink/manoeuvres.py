"""The full vehicle's manoeuvres by name (braking, acceleration, turn, lane-change,
combined, twist, bump, random): the inputs :func:`hydrolink.simulate_full` takes, used by
scenarios/full_vehicle.py (through hydrolink.thesis.layouts) and ``hydrolink run``."""

from __future__ import annotations

from typing import Optional, Tuple, TypedDict

from . import excitation
from .analysis import roads
from .config import G


class ManoeuvreInputs(TypedDict, total=False):
    """The inputs of a manoeuvre, as :func:`hydrolink.simulate_full` takes them."""

    road: excitation.RoadInput
    rear_road: excitation.RoadInput
    lateral: excitation.AccelerationInput
    longitudinal: excitation.AccelerationInput
    speed: float


def manoeuvre(name: str, speed: float = 20.0, seed: int = 1,
              duration: Optional[float] = None) -> Tuple[ManoeuvreInputs, float]:
    """name -> (simulate_full keyword arguments, t_end): the manoeuvres of the issue."""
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


