"""Rerun recordings of runs: one place for entity paths, units, colours and blueprints.

Runs of any vehicle (record_runs), per run label (e.g. the preset name), with the stations
of its vehicle (left, right on the roll plane; FL, FR, ... on axles named front, ...)::

  world/<label>/{body, axle or <axle>_axle (front_axle, ...), struts, name}   the vehicle (x right, y forward, z up)
  signals/<label>/body/{bounce, roll, vertical_acceleration, roll_acceleration} (and pitch with two axles or more)
  signals/<label>/strut_<station>/{chamber_I, chamber_II, accumulator, gas_temperature,
                                   deflection, stop_force, damper_flow, damper_stage, cavitating}
  signals/<label>/tyre_<station>/{force, in_contact}, signals/<label>/road/<station>,
  signals/<label>/input/lateral_acceleration (and longitudinal_acceleration with two axles or more)
  signals/<label>/<pipe>/{flow, reynolds}   pipe_right_I_to_left_II on the roll plane, pipe_<k> otherwise
  signals/reference/vapour_pressure                     the cavitation threshold
  warnings/<label>                                       text log: cavitation, tyre lift-off, end stops

Curves against another quantity (record_curves): curves/<family>/<run> on a sequence
timeline named for that quantity and its unit (e.g. "deflection_mm").

Every series is logged in the unit its name states (mm, mrad, kPa abs, kN, L/s); values
whose magnitude is below ROUND_OFF of that unit are logged as zero (numerical noise of a
symmetric run would otherwise fill a plot). Every view lists its entities explicitly: the
viewer's filter language has no mid-path wildcard. Plot legends are off (they cover the
curves); the colour key is the text panel above the tabs and the labels in the 3-D view.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Dict, Iterable, List, Mapping, Optional, Sequence, Set, Tuple, Union

import numpy as np
import numpy.typing as npt

from .._typing import FloatArray, PathLike
from .atomic import atomic_path
from ..full_vehicle import FullResult
from ..simulation import Result

if TYPE_CHECKING:  # imported where used: rerun is not loaded by import hydrolink
    import rerun as rr
    import rerun.blueprint as rrb

#: An RGB colour, each channel in [0, 255].
RGB = Tuple[int, int, int]
#: One curve of :func:`record_curves`: x, y, the series' name (with its unit) and its colour.
Curve = Tuple[npt.ArrayLike, npt.ArrayLike, str, Sequence[int]]

#: One colour per preset (RGB), used by the recording and by plots.
COLOURS: Dict[str, RGB] = {
    "unconnected": (31, 119, 180),
    "anti-roll-bar": (255, 127, 14),
    "IC-1": (44, 160, 44),
    "IC-2": (214, 39, 40),
    "IC-3": (148, 103, 189),
}
_FALLBACK: List[RGB] = [(140, 86, 75), (227, 119, 194), (23, 190, 207), (188, 189, 34), (255, 187, 120),
                        (152, 223, 138), (255, 152, 150), (197, 176, 213)]
_COLOUR_NAMES: Dict[RGB, str] = {
    (31, 119, 180): "blue", (255, 127, 14): "orange", (44, 160, 44): "green", (214, 39, 40): "red",
    (148, 103, 189): "purple", (140, 86, 75): "brown", (227, 119, 194): "pink", (23, 190, 207): "cyan",
    (188, 189, 34): "olive", (255, 187, 120): "light orange", (152, 223, 138): "light green",
    (255, 152, 150): "light red", (197, 176, 213): "light purple", (0, 0, 0): "black", (200, 200, 200): "light grey"}

BODY_HEIGHT = 1.4    # m, drawn height of the body centre above the axle centre
BODY_HALF = (1.25, 1.0, 0.35)   # m, half sizes of the drawn body box (x lateral, y, z)
AXLE_HALF = (1.1, 0.12, 0.12)
SPACING = 3.2        # m between vehicles placed side by side
FULL_SPACING = 4.0   # m between full vehicles placed side by side
AXLE_GREY: RGB = (150, 150, 150)
STRUT_GREY: RGB = (200, 200, 200)
NAME_COLOUR: RGB = (235, 235, 235)
VAPOUR_PRESSURE = 2.0e3  # Pa abs, hl.CompressibleHydraulics().vapour_pressure: the line drawn in pressure views
#: Below this magnitude (in the unit a series is logged in) a value is numerical noise.
ROUND_OFF = 1e-9
#: Runs longer than this many samples are shown every k-th sample (the PNG and the printed
#: metrics use every sample): a person cannot see more, and the file stays small.
MAX_DISPLAY_SAMPLES = 4000

SIDES = ("left", "right")
CHAMBERS = (("chamber_I", "chamber I"), ("chamber_II", "chamber II"), ("accumulator", "accumulator gas"))
STAGE_MEANING = "1 fixed orifice, 2 valve opening, 3 valve open"


def colour(label: str, index: int = 0) -> RGB:
    """The colour of a run: its preset's (:data:`COLOURS`, also for labels that start with a
    preset's name), else the ``index``-th of a fallback palette."""
    if label in COLOURS:
        return COLOURS[label]
    for name, rgb in COLOURS.items():  # "IC-3 multistage", "step_fixed" ...: the preset's colour family
        if label.startswith(name + " ") or label.startswith(name + "_"):
            return rgb if index == 0 else _FALLBACK[index % len(_FALLBACK)]
    return _FALLBACK[index % len(_FALLBACK)]


def colour_name(rgb: Sequence[int]) -> str:
    """A colour's name for the recording's key ("blue", ...), else its "rgb(r, g, b)"."""
    key = (int(rgb[0]), int(rgb[1]), int(rgb[2]))
    return _COLOUR_NAMES.get(key, "rgb" + str(key))


def _run_colours(labels: Sequence[str]) -> Dict[str, RGB]:
    """Distinct colours for the runs of one recording: the preset's own where it is free."""
    out: Dict[str, RGB] = {}
    used: Set[RGB] = set()
    for label in labels:
        c = COLOURS.get(label) or next((rgb for name, rgb in COLOURS.items()
                                        if label.startswith((name + " ", name + "_")) and rgb not in used), None)
        if c is None or c in used:
            c = next(rgb for rgb in _FALLBACK if rgb not in used)
        used.add(c)
        out[label] = c
    return out


def slug(label: str) -> str:
    """A run label as an entity-path part (the viewer takes a space as a path error)."""
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in label)


def shown(y: npt.ArrayLike) -> FloatArray:
    """Values as a viewer should show them: numerical noise below ROUND_OFF is zero."""
    a = np.asarray(y, dtype=np.float64)
    out: FloatArray = np.where(np.abs(a) < ROUND_OFF, 0.0, a)
    return out


def display_stride(n: int, max_samples: int = MAX_DISPLAY_SAMPLES) -> int:
    """Every how many samples a run of n samples is shown (1: all)."""
    return max(1, int(np.ceil(n / max_samples)))


# -- views --------------------------------------------------------------------------------------

@dataclass
class _Tabs:
    """The views of a recording grouped in named tabs: tab -> list of (title, entity paths)."""

    tabs: Dict[str, List[Tuple[str, List[str]]]] = field(default_factory=dict)

    def add(self, tab: str, title: str, paths: Iterable[str]) -> None:
        paths = list(paths)
        if paths:
            self.tabs.setdefault(tab, []).append((title, paths))


def _series_view(title: str, paths: Sequence[str]) -> rrb.TimeSeriesView:
    import rerun.blueprint as rrb

    return rrb.TimeSeriesView(name=title, origin="/", contents=[f"+ /{p}" for p in paths],
                              plot_legend=rrb.PlotLegend(visible=False))


def _tab_container(name: str, views: Sequence[Tuple[str, List[str]]]) -> rrb.Grid:
    import rerun.blueprint as rrb

    return rrb.Grid(*[_series_view(t, p) for t, p in views], name=name, grid_columns=2 if len(views) > 1 else 1)


def _key_markdown(colours: Mapping[str, RGB], note: str) -> str:
    key = " · ".join(f"**{label}**: {colour_name(c)}" for label, c in colours.items())
    return f"Colours: {key}  \n{note}"


def _log_key(rec: rr.RecordingStream, colours: Mapping[str, RGB], note: str) -> None:
    import rerun as rr

    rec.log("about/key", rr.TextDocument(_key_markdown(colours, note), media_type=rr.MediaType.MARKDOWN), static=True)


def _scalar(rec: rr.RecordingStream, path: str, t: rr.TimeColumn, y: npt.ArrayLike, name: str, col: Sequence[int], width: float = 1.5) -> None:
    import rerun as rr

    rec.send_columns(path, indexes=[t], columns=rr.Scalars.columns(scalars=shown(y)))
    rec.log(path, rr.SeriesLines(colors=[col], names=[name], widths=[width]), static=True)


def _camera(n: int, spacing: float, depth: float) -> rrb.EyeControls3D:
    """An eye behind and above the row of n vehicles that frames all of them."""
    import rerun.blueprint as rrb

    width = (n - 1) * spacing + 3.0
    cx = 0.5 * (n - 1) * spacing
    dist = max(6.0, 1.25 * width + depth)
    return rrb.EyeControls3D(position=[cx, -dist, 0.45 * dist], look_target=[cx, 0.0, 0.9], eye_up=[0.0, 0.0, 1.0])


def _scene_view(name: str, n: int, spacing: float, depth: float) -> rrb.Spatial3DView:
    import rerun.blueprint as rrb

    return rrb.Spatial3DView(name=name, origin="/world", eye_controls=_camera(n, spacing, depth))


# -- roll-plane runs ----------------------------------------------------------------------------

def pipe_names(res: Result) -> List[str]:
    """Each pipe named by what it joins (the roll interconnection, eq 2.38: chamber I of the
    opposite strut to chamber II; pipe k feeds strut k's circuit)."""
    n = res.pipe_flow.shape[1]
    if n == 2:
        return ["pipe_right_I_to_left_II", "pipe_left_I_to_right_II"]
    return [f"pipe_{k}" for k in range(n)]


def _log_vehicle_name(rec: rr.RecordingStream, base: str, label: str, col: Sequence[int], height: float) -> None:
    import rerun as rr

    # Light label text above the body: a label drawn on the body's own colour is unreadable.
    rec.log(f"{base}/name", rr.Points3D([[0.0, 0.0, height]], radii=[0.01], colors=[NAME_COLOUR], labels=[label],
                                       show_labels=True), static=True)


@dataclass(frozen=True)
class _Drawing:
    """What the recording draws and plots of one run, either kind of vehicle: its stations,
    where they sit, its axles and which columns of q move the body."""

    stations: Tuple[str, ...]
    positions: FloatArray  # (nstation, 2) m: x forward, y right, of each strut from the c.g.
    axles: Tuple[Tuple[str, float, int, int], ...]  # entity name, x [m], q columns of its bounce and roll
    pitch: Optional[int]  # the q column of body pitch (None: the roll plane has none)
    roll: int  # the q column of body roll
    half: Tuple[float, float, float]  # m, half sizes of the drawn body box (x lateral, y, z)
    cg_y: float  # m, the c.g. forward of the drawn body's middle
    pipes: Tuple[str, ...]
    longitudinal: Optional[FloatArray]


def _drawing(res: Union[Result, FullResult]) -> _Drawing:
    if isinstance(res, FullResult):
        veh = res.vehicle
        pos = veh.station_positions()
        axles = tuple((f"{a}_axle", float(pos[2 * j, 0]), 3 + 2 * j, 4 + 2 * j) for j, a in enumerate(veh.axle_names))
        return _Drawing(veh.stations, pos, axles, 1, 2, (float(np.abs(pos[:, 1]).max()) + 0.3, 0.5 * veh.body_length,
                                                          BODY_HALF[2]),
                        float(pos[0, 0] - 0.5 * veh.wheelbase), tuple(f"pipe_{k}" for k in range(res.pipe_flow.shape[1])),
                        res.longitudinal)
    ll, lr = res.config.side("strut_half_track")
    return _Drawing(SIDES, np.array([[0.0, -ll], [0.0, lr]]), (("axle", 0.0, 2, 3),), None, 1, BODY_HALF, 0.0,
                    tuple(pipe_names(res)), None)


def _log_run(rec: rr.RecordingStream, label: str, res: Union[Result, FullResult], index: int,
             col: Sequence[int] = (0, 0, 0), spacing: float = SPACING) -> None:
    """One run of either kind of vehicle: its 3-D vehicle ``index`` places ``spacing`` m
    apart, and every signal under signals/<label>/."""
    import rerun as rr

    d = _drawing(res)
    k = display_stride(len(res.t))
    ts = res.t[::k]
    q = res.q[::k]
    t = rr.TimeColumn("time", duration=ts)
    base = f"world/{slug(label)}"
    rec.log(base, rr.Transform3D(translation=[index * spacing, 0.0, 0.0]), static=True)
    rec.log(f"{base}/body", rr.Boxes3D(half_sizes=[d.half], colors=[col], fill_mode="solid"), static=True)
    _log_vehicle_name(rec, base, label, col, BODY_HEIGHT + d.half[2] + 0.6)
    n = len(ts)
    zero = np.zeros(n)
    pitch = q[:, d.pitch] if d.pitch is not None else zero
    roll = q[:, d.roll]
    rec.send_columns(f"{base}/body", indexes=[t], columns=rr.Transform3D.columns(
        translation=np.c_[zero, zero + d.cg_y, BODY_HEIGHT + q[:, 0]], quaternion=_quaternions(pitch, roll)))
    for name, x, zc, rc in d.axles:
        rec.log(f"{base}/{name}", rr.Boxes3D(half_sizes=[AXLE_HALF], colors=[AXLE_GREY], fill_mode="solid"), static=True)
        rec.send_columns(f"{base}/{name}", indexes=[t], columns=rr.Transform3D.columns(
            translation=np.c_[zero, zero + d.cg_y + x, q[:, zc]], rotation_axis_angle=_rot(q[:, rc])))
    # Strut end points in the vehicle frame: axle mount and body mount of each station.
    strips = []
    for s in range(len(d.stations)):
        x, y = d.positions[s]
        _, _, zc, rc = d.axles[s // 2]
        bottom = np.c_[np.full(n, y), np.full(n, d.cg_y + x), q[:, zc] + y * q[:, rc]]
        top = np.c_[np.full(n, y), np.full(n, d.cg_y + x), BODY_HEIGHT - d.half[2] + q[:, 0] + x * pitch + y * roll]
        strips.append(np.stack([bottom, top], axis=1))
    arr = np.stack(strips, axis=1)  # (n, stations, 2 points, 3)
    rec.send_columns(f"{base}/struts", indexes=[t],
                     columns=rr.LineStrips3D.columns(strips=arr.reshape(-1, 2, 3)).partition([len(d.stations)] * n))
    rec.log(f"{base}/struts", rr.LineStrips3D.from_fields(colors=[STRUT_GREY], radii=[0.04]), static=True)
    sig = f"signals/{slug(label)}"

    def put(path: str, y: npt.ArrayLike, name: str) -> None:
        _scalar(rec, f"{sig}/{path}", t, np.asarray(y)[::k], f"{label} {name}", col)

    put("body/bounce", 1e3 * res.q[:, 0], "body bounce [mm]")
    if d.pitch is not None:
        put("body/pitch", 1e3 * res.q[:, d.pitch], "body pitch, + lifts the front [mrad]")
    put("body/roll", 1e3 * res.q[:, d.roll], "body roll, + lifts the right [mrad]")
    put("body/vertical_acceleration", res.qdd[:, 0], "body vertical acceleration [m/s²]")
    put("body/roll_acceleration", res.qdd[:, d.roll], "body roll acceleration [rad/s²]")
    for s, st in enumerate(d.stations):
        sp = f"strut_{st}"
        for key, p, what in (("chamber_I", res.p1, "chamber I"), ("chamber_II", res.p2, "chamber II"),
                             ("accumulator", res.p3, "accumulator gas")):
            put(f"{sp}/{key}", p[:, s] / 1e3, f"{st} {what} [kPa abs]")
        put(f"{sp}/gas_temperature", res.gas_temperature[:, s], f"{st} accumulator gas temperature [K]")
        put(f"{sp}/deflection", 1e3 * res.z[:, s], f"{st} strut deflection, extension > 0 [mm]")
        put(f"{sp}/stop_force", res.stop_force[:, s] / 1e3, f"{st} end-stop force, extending > 0 [kN]")
        put(f"{sp}/damper_flow", 1e3 * res.orifice_flow[:, s], f"{st} damper flow to the accumulator [L/s]")
        put(f"{sp}/damper_stage", res.damper_stage[:, s].astype(float), f"{st} damper stage [{STAGE_MEANING}]")
        put(f"{sp}/cavitating", res.cavitating[:, s].astype(float), f"{st} cavitating [1 = below vapour pressure]")
        put(f"tyre_{st}/force", res.tyre_force[:, s] / 1e3, f"{st} tyre force over static [kN]")
        put(f"tyre_{st}/in_contact", res.in_contact[:, s].astype(float), f"{st} tyre on the ground [1 = in contact]")
        put(f"road/{st}", 1e3 * res.road[:, s], f"road under the {st} tyre [mm]")
    put("input/lateral_acceleration", res.lateral, "lateral acceleration input [m/s²]")
    if d.longitudinal is not None:
        put("input/longitudinal_acceleration", d.longitudinal, "longitudinal acceleration input [m/s²]")
    for j, pipe in enumerate(d.pipes):
        put(f"{pipe}/flow", 1e3 * res.pipe_flow[:, j], f"{pipe.replace('_', ' ')}: flow to the accumulator [L/s]")
        put(f"{pipe}/reynolds", res.pipe_reynolds[:, j], f"{pipe.replace('_', ' ')}: Reynolds number [-]")
    _log_warnings(rec, label, res.t, res.cavitating, d.stations, res.in_contact, res.stop_force, "strut")


def _log_warnings(rec: rr.RecordingStream, label: str, t: np.ndarray, cavitating: np.ndarray, names: Sequence[str],
                  in_contact: np.ndarray, stop_force: np.ndarray, what: str) -> None:
    """A text log of the moments a run leaves the model's comfort zone: a chamber below the
    vapour pressure, a tyre off the ground (no load: lift-off, or the thesis' tyre pulling),
    a strut on an end stop; one line when none."""
    import rerun as rr

    lines: List[Tuple[float, str, str]] = []
    for s, name in enumerate(names):
        for flag, text in ((cavitating[:, s], f"{what} {name}: a chamber below the vapour pressure (cavitation)"),
                           (~np.asarray(in_contact[:, s], bool), f"tyre {name}: no load (lift-off)"),
                           (stop_force[:, s] > 0.0, f"{what} {name}: on its bump stop"),
                           (stop_force[:, s] < 0.0, f"{what} {name}: on its rebound stop")):
            on = np.flatnonzero(np.diff(np.r_[0, np.asarray(flag, int)]) == 1)
            off = np.flatnonzero(np.diff(np.r_[np.asarray(flag, int), 0]) == -1)
            for a, b in zip(on, off):
                lines.append((float(t[a]), text + f" for {t[b] - t[a] + (t[1] - t[0] if len(t) > 1 else 0):.3f} s", "WARN"))
    path = f"warnings/{slug(label)}"
    # Logged on the timeline, not static: the viewer's text log lists only timed rows.
    rec.set_time("time", duration=float(t[0]) if len(t) else 0.0)
    if not lines:
        rec.log(path, rr.TextLog(f"{label}: no cavitation, every tyre loaded and every strut clear of its stops "
                                 "throughout", level="INFO"))
    else:
        rec.log(path, rr.TextLog(f"{label}: {len(lines)} warning(s) follow, at their times", level="WARN"))
    for when, text, level in sorted(lines):
        rec.set_time("time", duration=when)
        rec.log(path, rr.TextLog(f"{label}: {text}", level=level))
    rec.reset_time()


def _station_title(st: str) -> str:
    """A station as a panel's title starts: "Left strut" (the roll plane's sides), "FL"."""
    return f"{st.capitalize()} strut" if st in SIDES else st


def _tabs(runs: Mapping[str, Union[Result, FullResult]]) -> _Tabs:
    """The panels of every run's signals (_log_run's paths), a station's only over the runs
    whose vehicle has it, stations front to rear (in the order of the vehicle with the most,
    then any others as the first vehicle that has each names them)."""
    labels = list(runs)
    drawn = {lab: _drawing(r) for lab, r in runs.items()}
    stations = list(dict.fromkeys(st for d in sorted(drawn.values(), key=lambda d: -len(d.stations))
                                  for st in d.stations))
    tabs = _Tabs()

    def each(suffix: str, only: Optional[Callable[[_Drawing], bool]] = None) -> List[str]:
        return [f"signals/{slug(lab)}/{suffix}" for lab in labels if only is None or only(drawn[lab])]

    def at(st: str) -> Callable[[_Drawing], bool]:
        return lambda d: st in d.stations

    pitched = any(d.pitch is not None for d in drawn.values())
    for suffix, title in (("body/bounce", "Body bounce [mm]"), ("body/pitch", "Body pitch, + lifts the front [mrad]"),
                          ("body/roll", "Body roll, + lifts the right [mrad]"),
                          ("body/vertical_acceleration", "Body vertical acceleration [m/s²]"),
                          ("body/roll_acceleration", "Body roll acceleration [rad/s²]")):
        if suffix == "body/pitch" and not pitched:
            continue
        tabs.add("Body motion", title, each(suffix, (lambda d: d.pitch is not None) if suffix == "body/pitch" else None))
    # The pressures: one tab for a pair of stations, a tab per chamber for more.
    for key, what in CHAMBERS:
        for st in stations:
            vapour = ["signals/reference/vapour_pressure"] if key != "accumulator" else []
            tab = "Strut pressures" if len(stations) <= 2 else f"Pressures: {what}"
            tabs.add(tab, f"{_station_title(st)}, {what} [kPa abs]", each(f"strut_{st}/{key}", at(st)) + vapour)
    for tab, title, series in (("Deflection and damper", "strut deflection, extension > 0 [mm]", "strut_{}/deflection"),
                               ("Deflection and damper", "end-stop force, extending > 0 [kN]", "strut_{}/stop_force"),
                               ("Deflection and damper", "damper flow to the accumulator [L/s]", "strut_{}/damper_flow"),
                               ("Deflection and damper", f"damper stage [{STAGE_MEANING}]", "strut_{}/damper_stage")):
        for st in stations:
            tabs.add(tab, f"{_station_title(st)} {title}", each(series.format(st), at(st)))
    pipes = list(dict.fromkeys(p for d in drawn.values() for p in d.pipes))
    for suffix, what in (("flow", "flow to the accumulator [L/s]"), ("reynolds", "Reynolds number [-]")):
        for pipe in pipes:
            tabs.add("Pipes", f"{pipe.replace('_', ' ')}: {what}", each(f"{pipe}/{suffix}", lambda d: pipe in d.pipes))
    for title, series in (("tyre force over static [kN]", "tyre_{}/force"),
                          ("tyre on the ground [1 = in contact]", "tyre_{}/in_contact"),
                          ("road under the tyre [mm]", "road/{}")):
        for st in stations:
            tabs.add("Tyres and road", f"{st.capitalize() if st in SIDES else st} {title}", each(series.format(st), at(st)))
    tabs.add("Tyres and road", "Lateral acceleration input [m/s²]", each("input/lateral_acceleration"))
    if any(d.longitudinal is not None for d in drawn.values()):
        tabs.add("Tyres and road", "Longitudinal acceleration input [m/s²]",
                 each("input/longitudinal_acceleration", lambda d: d.longitudinal is not None))
    for title, series in (("cavitating [1 = below vapour pressure]", "strut_{}/cavitating"),
                          ("accumulator gas temperature [K]", "strut_{}/gas_temperature")):
        for st in stations:
            tabs.add("Warnings", f"{_station_title(st)} {title}", each(series.format(st), at(st)))
    return tabs


def _warnings_log_view() -> rrb.TextLogView:
    import rerun.blueprint as rrb

    return rrb.TextLogView(name="Warnings (cavitation, tyre lift-off, end stops)", origin="/warnings")


def _spacing(runs: Mapping[str, Union[Result, FullResult]]) -> float:
    """m between the vehicles placed side by side: a full vehicle's body is wider."""
    return FULL_SPACING if any(isinstance(r, FullResult) for r in runs.values()) else SPACING


def blueprint(runs: Mapping[str, Union[Result, FullResult]], note: str) -> rrb.Blueprint:
    """Tabs: body motion beside the 3-D scene, strut pressures with the vapour-pressure line,
    deflection and damper, pipes, tyres and road, warnings (with the text log)."""
    depth = 4.0 if any(isinstance(r, FullResult) for r in runs.values()) else 0.0
    return _tabbed(_tabs(runs), _scene_view("Vehicles, seen from behind (real scale)", len(runs), _spacing(runs), depth))


def _tabbed(tabs: _Tabs, scene: rrb.Spatial3DView) -> rrb.Blueprint:
    """The key above the tabs; the first tab beside the 3-D scene, the warnings' series
    beside their text log, every other tab a grid."""
    import rerun.blueprint as rrb

    containers: List[rrb.Container] = []
    for i, (name, views) in enumerate(tabs.tabs.items()):
        if i == 0:
            containers.append(rrb.Horizontal(scene, rrb.Vertical(*[_series_view(t, p) for t, p in views]),
                                             name=name, column_shares=[1, 1]))
        elif name == "Warnings":
            containers.append(rrb.Horizontal(_warnings_log_view(), rrb.Grid(*[_series_view(t, p) for t, p in views],
                                                                             grid_columns=2),
                                             name=name, column_shares=[1, 2]))
        else:
            containers.append(_tab_container(name, views))
    key = rrb.TextDocumentView(name="Key", origin="/about/key")
    return rrb.Blueprint(rrb.Vertical(key, rrb.Tabs(*containers, active_tab=0), row_shares=[1, 11]),
                         rrb.TimePanel(timeline="time", state="collapsed", play_state="paused"), collapse_panels=True)


def _rot(theta: npt.ArrayLike) -> List[rr.RotationAxisAngle]:
    # Positive roll lifts the right side (+x): a rotation about -y (the view from behind).
    import rerun as rr
    return [rr.RotationAxisAngle(axis=[0.0, -1.0, 0.0], angle=float(a)) for a in np.asarray(theta, np.float64)]


def _note(runs: Mapping[str, Union[Result, FullResult]]) -> str:
    n = max(len(r.t) for r in runs.values())
    k = display_stride(n)
    dt = float(np.median(np.diff(next(iter(runs.values())).t))) if n > 1 else 0.0
    shown_as = f"every sample (Δt {1e3 * dt:g} ms)" if k == 1 else \
        f"every {ordinal(k)} sample (Δt {1e3 * k * dt:g} ms; the PNG and the printed metrics use all {n})"
    groups: List[List[str]] = []
    for label, r in runs.items():
        for g in groups:
            q0 = runs[g[0]].q
            # Alike to a nanometre / nanoradian: no plot can tell them apart.
            if r.q.shape == q0.shape and np.allclose(r.q, q0, rtol=0.0, atol=1e-9):
                g.append(label)
                break
        else:
            groups.append([label])
    alike = "; ".join(" and ".join(g) for g in groups if len(g) > 1)
    alike = f" Runs with the same body motion (their curves lie on each other): {alike}." if alike else ""
    return f"Time histories show {shown_as}; values below {ROUND_OFF:g} of their unit are shown as zero.{alike}"


def ordinal(k: int) -> str:
    """1st, 2nd, 3rd, 4th ... (for "every 16th sample shown")."""
    return f"{k}{'th' if 10 <= k % 100 <= 20 else {1: 'st', 2: 'nd', 3: 'rd'}.get(k % 10, 'th')}"


def _save(path: PathLike, application: str, bp: rrb.Blueprint,
          body: Callable[[rr.RecordingStream], None]) -> Path:
    import rerun as rr

    target = Path(path)
    with atomic_path(target) as tmp:
        rec = rr.RecordingStream(application)
        try:
            rec.save(str(tmp), default_blueprint=bp)
            body(rec)
            rec.flush()
        finally:
            # Close the file sink before atomic_path renames or deletes the file: a sink
            # left open by a failed run would write on into it from the SDK's thread.
            rec.disconnect()
    return target


def record_runs(path: PathLike, runs: Mapping[str, Union[Result, FullResult]], application: str) -> Path:
    """Write one .rrd with every run of ``runs`` (label -> Result or FullResult: vehicles on
    any number of axles, side by side), atomically: the key, every run (:func:`_log_run`) and
    the vapour-pressure line, with the blueprint of :func:`blueprint`."""
    import rerun as rr

    colours = _run_colours(list(runs))
    note = _note(runs)
    spacing = _spacing(runs)

    def body(rec: rr.RecordingStream) -> None:
        rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        _log_key(rec, colours, note)
        for i, (label, res) in enumerate(runs.items()):
            _log_run(rec, label, res, i, colours[label], spacing)
        t = np.array([min(r.t[0] for r in runs.values()), max(r.t[-1] for r in runs.values())])
        _scalar(rec, "signals/reference/vapour_pressure", rr.TimeColumn("time", duration=t),
                np.full(2, VAPOUR_PRESSURE / 1e3), "vapour pressure [kPa abs]", (200, 200, 200), 1.0)

    return _save(path, application, blueprint(runs, note), body)


# -- reading back ---------------------------------------------------------------------------------

def read_scalars(path: PathLike) -> Dict[str, Tuple[FloatArray, FloatArray]]:
    """Read a recording back: entity path -> (time [s], values) of every scalar series,
    gathering all chunks of an entity (the SDK may split one over several)."""
    import rerun as rr

    parts: Dict[str, List[Tuple[FloatArray, FloatArray]]] = {}
    for chunk in rr.chunk.RrdReader(str(path)).stream().to_chunks():
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if "Scalars:scalars" not in names or "time" not in names:
            continue
        t = batch.column("time").cast("int64").to_numpy() * 1e-9
        v = np.array([row[0] for row in batch.column("Scalars:scalars").to_pylist()], dtype=float)
        parts.setdefault(chunk.entity_path, []).append((t, v))
    out: Dict[str, Tuple[FloatArray, FloatArray]] = {}
    for entity, chunks in parts.items():
        t = np.concatenate([c[0] for c in chunks])
        v = np.concatenate([c[1] for c in chunks])
        order = np.argsort(t, kind="stable")
        out[entity] = (t[order], v[order])
    return out


def entity_paths(path: PathLike) -> Set[str]:
    """Every entity path in a recording."""
    import rerun as rr

    return {chunk.entity_path for chunk in rr.chunk.RrdReader(str(path)).stream().to_chunks()}


# -- curves against another quantity --------------------------------------------------------------

def record_curves(path: PathLike, curves: Mapping[str, Curve], application: str, axis: str, scale: float,
                  views: Optional[Sequence[Tuple[str, Sequence[str]]]] = None, note: str = "",
                  points: bool = False) -> Path:
    """Characteristics (y against x, not against time) as scalar series on one sequence
    timeline ``axis``, named for the quantity and its unit, holding round(x * scale): e.g.
    axis "frequency_mHz", scale 1000; the viewer opens on that timeline. curves: entity
    path "<family>/<run>" -> (x, y, label with unit, colour). views: (title, families)
    (default: one view per family). Every x of a curve must fall on its own integer of the
    timeline (ValueError otherwise: two points would merge). Curves against another
    quantity belong in another recording or the PNG (the viewer has one timeline at a time).
    points: also mark each sample (a design front is discrete)."""
    import rerun as rr
    import rerun.blueprint as rrb

    families: Dict[str, List[str]] = {}
    for entity in curves:
        families.setdefault(entity.split("/")[0], []).append(entity)
    views = list(views) if views is not None else [(fam.replace("_", " "), [fam]) for fam in families]
    seqs: Dict[str, np.ndarray] = {}
    for entity, (x, *_rest) in curves.items():
        seq = np.round(np.asarray(x, float) * scale).astype(np.int64)
        if len(np.unique(seq)) != len(seq):
            raise ValueError(f"scale: {scale:g} puts two x of {entity!r} on one integer of timeline {axis!r}; "
                             "expected a scale that separates them")
        seqs[entity] = seq
    colours: Dict[str, RGB] = {}
    for entity, (_x, _y, _lab, col) in curves.items():
        colours.setdefault(entity.split("/")[-1].replace("_", " "), (int(col[0]), int(col[1]), int(col[2])))
    same = _coinciding(curves, families)
    series = []
    for title, fams in views:
        paths = [e for fam in fams for e in families.get(fam, [])]
        lo = int(min(seqs[e].min() for e in paths)) if paths else 0
        hi = int(max(seqs[e].max() for e in paths)) if paths else 1
        # The x axis fitted to the curves: a sequence timeline otherwise opens on a window
        # of about a thousand steps around the cursor (transmissibility: 0.2..1.2 Hz only).
        axis_x = rrb.TimeAxis(view_range=rr.TimeRange(start=rr.TimeRangeBoundary.absolute(seq=lo),
                                                      end=rr.TimeRangeBoundary.absolute(seq=hi)))
        series.append(rrb.TimeSeriesView(name=title, origin="/", contents=[f"+ /curves/{e}" for e in paths],
                                         plot_legend=rrb.PlotLegend(visible=False), axis_x=axis_x))
    key_note = (f"Horizontal axis: the timeline **{axis}**. " + same + note).strip()
    bp = rrb.Blueprint(rrb.Vertical(rrb.TextDocumentView(name="Key", origin="/about/key"),
                                    rrb.Grid(*series, grid_columns=2 if len(series) > 1 else 1), row_shares=[1, 8]),
                       rrb.TimePanel(timeline=axis, state="collapsed", play_state="paused"), collapse_panels=True)

    def body(rec: rr.RecordingStream) -> None:
        key = " · ".join(f"**{lab}**: {colour_name(c)}" for lab, c in colours.items())
        rec.log("about/key", rr.TextDocument(f"{key_note}  \nColours: {key}", media_type=rr.MediaType.MARKDOWN),
                static=True)
        for entity, (x, y, label, col) in curves.items():
            rec.send_columns(f"curves/{entity}", indexes=[rr.TimeColumn(axis, sequence=seqs[entity])],
                             columns=rr.Scalars.columns(scalars=shown(y)))
            rec.log(f"curves/{entity}", rr.SeriesLines(colors=[col], names=[label], widths=[2.0]), static=True)
            if points:
                rec.log(f"curves/{entity}", rr.SeriesPoints(colors=[col], names=[label], marker_sizes=[4.0]), static=True)

    return _save(path, application, bp, body)


def _coinciding(curves: Mapping[str, Curve], families: Mapping[str, List[str]]) -> str:
    """A sentence naming curves of a family that lie on each other (one hides the other)."""
    out = []
    for fam, ents in families.items():
        groups: List[List[str]] = []
        for e in ents:
            y = np.asarray(curves[e][1], float)
            for g in groups:
                y0 = np.asarray(curves[g[0]][1], float)
                if y.shape == y0.shape and np.allclose(y, y0, rtol=1e-9, atol=1e-12):
                    g.append(e)
                    break
            else:
                groups.append([e])
        out += [f"{', '.join(x.split('/')[-1] for x in g)} coincide in {fam.replace('_', ' ')}" for g in groups if len(g) > 1]
    return ("Curves on top of each other: " + "; ".join(out) + ". ") if out else ""


def _quaternions(pitch: npt.ArrayLike, roll: npt.ArrayLike) -> FloatArray:
    """xyzw quaternions of pitch (about +x: lifts the front, +y) then roll (about -y: lifts +x)."""
    hp, hr = 0.5 * np.asarray(pitch), 0.5 * np.asarray(roll)
    qp = np.c_[np.sin(hp), np.zeros_like(hp), np.zeros_like(hp), np.cos(hp)]
    qr = np.c_[np.zeros_like(hr), -np.sin(hr), np.zeros_like(hr), np.cos(hr)]
    x1, y1, z1, w1 = qp.T
    x2, y2, z2, w2 = qr.T
    out: FloatArray = np.c_[w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2]
    return out
