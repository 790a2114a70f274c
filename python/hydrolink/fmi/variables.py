"""The FMU's variables: names, value references, causality, units and ranges. The value
references follow cpp/fmi/instance.hpp (time 0, inputs from 1 (road and its rate per wheel, lateral, and on a full vehicle longitudinal), Float64 outputs from 100, integer
outputs from 300, Boolean outputs from 400, parameters from 1000 in parameter-file order,
model-exchange states from 2000, their derivatives from 3000, the event indicators from 4000); the names mirror the Result's (``q.x_s``,
``p2.left``) and the C++ struct paths (``vehicle.sprung_mass``)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Optional

from .._field_docs import field_comments
from ..compressible import CompressibleHydraulics
from ..config import Config
from ..dampers import MultiStageDamper
from ..validity import CONDITIONS
from .parameter_file import Line

COORDINATES = (("x_s", "m"), ("theta_s", "rad"), ("x_u", "m"), ("theta_u", "rad"))
STATIONS = ("left", "right")
#: A two-axle vehicle's coordinates (FullResult.q) and stations; any vehicle's:
#: :func:`full_coordinates` and ``FullVehicle.stations``.
FULL_COORDINATES = (("z_b", "m"), ("phi", "rad"), ("theta", "rad"), ("z_f", "m"), ("theta_f", "rad"), ("z_r", "m"),
                    ("theta_r", "rad"))
FULL_STATIONS = ("FL", "FR", "RL", "RR")


def full_coordinates(names: tuple[str, ...]) -> tuple[tuple[str, str], ...]:
    """(name, unit) of a full vehicle's coordinates (``FullVehicle.coordinates``): the angles
    (phi, theta and the axles' theta_*) in rad, the rest in m."""
    return tuple((n, "rad" if n.startswith(("phi", "theta")) else "m") for n in names)
#: The validity conditions the FMU finds (Instance::check_validity; input_coverage is the
#: importer's, who gives every input at every step): bits of ``findings``.
FMU_CONDITIONS = ("cavitation", "large_angle", "tyre_lift_off", "end_stop", "turbulent_pipe", "damper_range")
INPUT_BASE, REAL_OUTPUT_BASE, INTEGER_OUTPUT_BASE, BOOLEAN_OUTPUT_BASE, PARAMETER_BASE = 1, 100, 300, 400, 1000
STATE_BASE, DERIVATIVE_BASE, EVENT_INDICATOR_BASE = 2000, 3000, 4000
#: Model exchange: the event indicators per station (Instance::get_event_indicators), in order.
EVENT_INDICATORS = (
    ("tyre_contact", "N", "the tyre force before the contact law, F_static + k (x_t - x) + c (xd_t - xd): "
                          "the tyre touches the road while > 0 (lift-off where it falls through 0)"),
    ("end_stop", "m", "the end stops: their reach d = max(-z - bump_travel, z - rebound_travel) while d <= 0, "
                      "their force over the stop stiffness (k d + k3 d^3 + c d') / k once reached: a stop pushes "
                      "(stop_force != 0) while > 0"),
    ("damper_crack", "Pa", "|p_23| - p_01 of the station's multistage damper (compression or rebound): "
                           "stage I below 0, the valve opens at 0; 1 without a multistage damper"),
    ("damper_open", "Pa", "|p_23| - p_02: the valve is fully open (stage III) above 0; 1 without a multistage damper"))


@dataclass(frozen=True)
class Variable:
    """One ScalarVariable (FMI 2.0) / Float64 or Int32 (FMI 3.0)."""
    name: str                             #: -, the variable's name (``q.theta_s``, ``vehicle.sprung_mass``)
    vr: int                               #: -, its value reference (cpp/fmi/instance.hpp)
    causality: str                        #: -, "independent", "input", "output", "parameter" or "local"
    kind: str = "Real"                    #: -, "Real" (Float64), "Integer" (Int32) or "Boolean"
    unit: str = ""                        #: -, the unit's name ("" for none)
    start: Optional[float] = None         #: its start value (None: calculated by the FMU)
    minimum: Optional[float] = None       #: the documented lower bound, or None
    maximum: Optional[float] = None       #: the documented upper bound, or None
    description: str = ""                 #: -, what it is
    derivative_of: Optional[int] = None   #: -, the state's index (0-based) in the variable list, for a derivative
    tunable: bool = False                 #: -, a parameter settable during the run
    depends_on: Optional[tuple[int, ...]] = None  #: -, a derivative's only dependencies (indices in the variable list), if known exactly
    event_indicator: bool = False         #: -, a model-exchange event indicator


def _per_s(unit: str, power: int) -> str:
    return unit + ("/s" if power == 1 else "/s^2")


def independent() -> list[Variable]:
    """time, the independent variable (value reference 0)."""
    return [Variable("time", 0, "independent", unit="s", description="simulation time")]


def inputs(stations: tuple[str, ...] = STATIONS) -> list[Variable]:
    """The road under each tyre, its rate, the lateral acceleration and (full vehicle) the
    longitudinal one."""
    names = [(f"road.{s}", "m", f"road elevation under the {s} tyre") for s in stations]
    names += [(f"road_rate.{s}", "m/s", f"its rate (tyre damping)") for s in stations]
    names += [("lateral", "m/s^2", "lateral acceleration a_y of the body, positive to the right")]
    if len(stations) > 2:  # a pitch for a_x to act on
        names += [("longitudinal", "m/s^2", "longitudinal acceleration a_x of the body, < 0 braking")]
    return [Variable(n, INPUT_BASE + i, "input", unit=u, start=0.0, description=d) for i, (n, u, d) in enumerate(names)]


def outputs(coordinates: tuple[tuple[str, str], ...] = COORDINATES,
            stations: tuple[str, ...] = STATIONS) -> list[Variable]:
    """Motions, strut deflections, pressures, forces (Real); damper stage, cavitation and
    the validity findings (Integer); tyre contact and the run's validity (Boolean)."""
    real: list[tuple[str, str, str]] = []
    for c, u in coordinates:
        real += [(f"q.{c}", u, f"{c} about static equilibrium"), (f"qd.{c}", _per_s(u, 1), f"rate of {c}"),
                 (f"qdd.{c}", _per_s(u, 2), f"acceleration of {c}")]
    for s in stations:
        real += [(f"z.{s}", "m", "strut deflection about equilibrium, extension > 0"),
                 (f"zd.{s}", "m/s", "strut velocity"), (f"p1.{s}", "Pa", "chamber I pressure (abs)"),
                 (f"p2.{s}", "Pa", "chamber II pressure (abs)"), (f"p3.{s}", "Pa", "accumulator gas pressure (abs)"),
                 (f"strut_force.{s}", "N", "force of the station's struts, increment over static"),
                 (f"tyre_force.{s}", "N", "tyre force increment over static, > 0 pushing the axle up"),
                 (f"stop_force.{s}", "N", "end-stop force of the station's struts, > 0 at the bump stop "
                                           "(extending), < 0 at the rebound stop, 0 free")]
    out = [Variable(n, REAL_OUTPUT_BASE + i, "output", unit=u, description=d) for i, (n, u, d) in enumerate(real)]
    ints: list[tuple[str, str]] = []
    for s in stations:
        ints += [(f"damper_stage.{s}", "damper stage 1, 2, 3"),
                 (f"cavitating.{s}", "1 where a chamber is below the vapour pressure")]
    ints.append(("findings", "the model-validity findings since initialization, bit k set for "
                 + ", ".join(f"{1 << k} {c}" for k, c in enumerate(CONDITIONS) if c in FMU_CONDITIONS)
                 + " (validity.CONDITIONS[k]; 0: none, as valid)"))
    out += [Variable(n, INTEGER_OUTPUT_BASE + i, "output", kind="Integer", description=d)
            for i, (n, d) in enumerate(ints)]
    out += [Variable(f"in_contact.{s}", BOOLEAN_OUTPUT_BASE + i, "output", kind="Boolean",
                     description="the tyre touches the road (total tyre force > 0); false: lifted off")
            for i, s in enumerate(stations)]
    out.append(Variable("valid", BOOLEAN_OUTPUT_BASE + len(stations), "output", kind="Boolean",
                        description="no model-validity finding since initialization (cavitation in the "
                        "incompressible fidelity, an angle beyond the small-angle range, a tyre off the "
                        "ground, an end stop reached); each finding is also logged once as a warning"))
    return out


def event_indicators(stations: tuple[str, ...]) -> list[Variable]:
    """Model exchange: the event indicators per station (FMI 3.0 declares them as variables)."""
    return [Variable(f"event.{name}.{s}", EVENT_INDICATOR_BASE + len(EVENT_INDICATORS) * j + k, "local", unit=unit,
                     description=doc, event_indicator=True)
            for j, s in enumerate(stations) for k, (name, unit, doc) in enumerate(EVENT_INDICATORS)]


_RANGE = re.compile(r"(>=|>|in [\[(])\s*([-+0-9.e]+)(?:,\s*([-+0-9.e]+)[\])])?")


def _full_doc(key: str, leaf: str) -> str:
    """A full vehicle's key: the field of FullVehicle, Axle, Strut, Node or Config it mirrors."""
    from ..full_vehicle import FullVehicle
    from ..hardware import Axle, Circuit, Node, Strut

    if ".link.pipe." in key:
        return field_comments(Node).get(f"pipe_{leaf}", "")
    if key.startswith("circuits["):
        return field_comments(Circuit).get(leaf, "")
    if key.startswith("vehicle.axles["):
        return field_comments(Axle).get(leaf, "")
    if key.startswith("vehicle.axle_distance["):
        return field_comments(Axle).get("position", "")
    if key.startswith("vehicle.struts["):
        return field_comments(Strut).get(leaf, "")
    if leaf == "roll_inertia":
        return field_comments(Config).get("sprung_inertia", "")
    return field_comments(FullVehicle).get(leaf, "") or _doc(key.removeprefix("vehicle."))


def _doc(key: str) -> str:
    """The ``#:`` comment of the Python field a key mirrors (unit, symbol, range)."""
    leaf = key.rsplit(".", 1)[-1].split("[")[0]
    if key.startswith(("vehicle.axles[", "vehicle.axle_distance[", "vehicle.struts[", "circuits[", "vehicle.fluid.", "vehicle.compressible.",
                       "vehicle.body_mass", "vehicle.pitch", "vehicle.wheelbase", "vehicle.cg_to", "vehicle.levelling")):
        return _full_doc(key, leaf)
    if key.startswith("compressible."):
        return field_comments(CompressibleHydraulics).get(leaf, "")
    if ".multistage." in key:
        return field_comments(MultiStageDamper).get(leaf, "")
    if key.startswith("pipe."):
        return field_comments(Config).get(f"pipe_{leaf}", "")
    return field_comments(Config).get(leaf, "")


def parameters(lines: list[Line]) -> list[Variable]:
    """The real-valued lines as parameters (fixed, or tunable: :data:`parameter_file.TUNABLE`),
    with units and the documented ranges."""
    out = []
    for i, line in enumerate(x for x in lines if x.real):
        doc = _doc(line.key)
        unit = doc.split(",")[0].replace(" per side", "").replace(" abs", "").strip()
        lo = hi = None
        m = _RANGE.search(doc)
        if m:
            lo = float(m.group(2))
            hi = float(m.group(3)) if m.group(3) else None
        out.append(Variable(line.key, PARAMETER_BASE + i, "parameter", unit="" if unit == "-" else unit,
                            start=float(line.text), minimum=lo, maximum=hi, description=doc, tunable=line.tunable))
    return out


def states(n: int, n_mechanical: int) -> list[Variable]:
    """Model exchange: the core's state y (q, qd about equilibrium, then the hydraulics).
    The mechanical ones start at 0 (static equilibrium) unless set before initialization;
    the hydraulic ones at the model's rest state, calculated at initialization (it moves
    with the parameters)."""
    return [Variable(f"y[{i}]", STATE_BASE + i, "local", start=0.0 if i < n_mechanical else None,
                     description="state of the core (VehicleModel)") for i in range(n)]
