"""Rerun recordings of runs: one place for entity paths, colours and the blueprint.

Entity tree (per run label, e.g. the preset name):
  world/<label>/body, world/<label>/axle   boxes whose transforms follow bounce and roll,
                                           seen from behind (x right, y forward, z up)
  world/<label>/struts                     the two struts as line strips
  signals/<label>/body/{roll_angle, vertical_acceleration, roll_acceleration}
  signals/<label>/strut_{left,right}/{p1, p2, p3, damper_stage, deflection}
  signals/<label>/road/{left, right}         the road under each tyre
on the timeline "time" (seconds). Real scale: millimetres of motion look small.
"""

from __future__ import annotations

from pathlib import Path
from typing import Dict, Iterable

import numpy as np

from .atomic import atomic_path
from ..simulation import Result

#: One colour per preset (RGB), used by the recording and by plots.
COLOURS = {
    "unconnected": (31, 119, 180),
    "anti-roll-bar": (255, 127, 14),
    "IC-1": (44, 160, 44),
    "IC-2": (214, 39, 40),
    "IC-3": (148, 103, 189),
}
_FALLBACK = [(140, 86, 75), (227, 119, 194), (127, 127, 127), (188, 189, 34), (23, 190, 207)]

BODY_HEIGHT = 1.4    # m, drawn height of the body centre above the axle centre
BODY_HALF = (1.25, 1.0, 0.35)   # m, half sizes of the drawn body box (x lateral, y, z)
AXLE_HALF = (1.1, 0.12, 0.12)
SPACING = 3.2        # m between vehicles placed side by side

SIGNALS_BODY = ("roll_angle", "vertical_acceleration", "roll_acceleration")
SIGNALS_STRUT = ("p1", "p2", "p3", "damper_stage", "deflection")


def colour(label: str, index: int = 0):
    return COLOURS.get(label, _FALLBACK[index % len(_FALLBACK)])


def _rot(theta):
    # Positive roll lifts the right side (+x): a rotation about -y (the view from behind).
    import rerun as rr
    return [rr.RotationAxisAngle(axis=[0.0, -1.0, 0.0], angle=float(a)) for a in theta]


def _log_run(rec, label: str, res: Result, index: int) -> None:
    import rerun as rr

    t = rr.TimeColumn("time", duration=res.t)
    col = colour(label, index)
    base = f"world/{label}"
    ll, lr = res.config.side("strut_half_track")
    rec.log(base, rr.Transform3D(translation=[index * SPACING, 0.0, 0.0]), static=True)
    rec.log(f"{base}/body", rr.Boxes3D(half_sizes=[BODY_HALF], colors=[col], labels=[label], fill_mode="solid"),
            static=True)
    rec.log(f"{base}/axle", rr.Boxes3D(half_sizes=[AXLE_HALF], colors=[(90, 90, 90)]), static=True)
    n = len(res.t)
    zero = np.zeros(n)
    rec.send_columns(f"{base}/body", indexes=[t], columns=rr.Transform3D.columns(
        translation=np.c_[zero, zero, BODY_HEIGHT + res.bounce], rotation_axis_angle=_rot(res.roll)))
    rec.send_columns(f"{base}/axle", indexes=[t], columns=rr.Transform3D.columns(
        translation=np.c_[zero, zero, res.axle_bounce], rotation_axis_angle=_rot(res.axle_roll)))
    # Strut end points in the vehicle frame: axle mount and body mount at -l_l and +l_r.
    strips = []
    for s, y in ((0, -ll), (1, lr)):
        bottom = np.c_[np.full(n, y), zero, res.axle_bounce + y * res.axle_roll]
        top = np.c_[np.full(n, y), zero, BODY_HEIGHT - BODY_HALF[2] + res.bounce + y * res.roll]
        strips.append(np.stack([bottom, top], axis=1))
    strips = np.stack(strips, axis=1)  # (n, 2 struts, 2 points, 3)
    rec.send_columns(f"{base}/struts", indexes=[t],
                     columns=rr.LineStrips3D.columns(strips=strips.reshape(-1, 2, 3)).partition([2] * n))
    rec.log(f"{base}/struts", rr.LineStrips3D.from_fields(colors=[(60, 60, 60)], radii=[0.03]), static=True)

    sig = f"signals/{label}"
    body = {"roll_angle": res.roll, "vertical_acceleration": res.qdd[:, 0], "roll_acceleration": res.qdd[:, 1]}
    for name, y in body.items():
        rec.send_columns(f"{sig}/body/{name}", indexes=[t], columns=rr.Scalars.columns(scalars=y))
        rec.log(f"{sig}/body/{name}", rr.SeriesLines(colors=[col], names=[f"{label} {name}"]), static=True)
    for s, side in enumerate(("left", "right")):
        rec.send_columns(f"{sig}/road/{side}", indexes=[t], columns=rr.Scalars.columns(scalars=res.road[:, s]))
        rec.log(f"{sig}/road/{side}", rr.SeriesLines(colors=[col], names=[f"{label} road {side}"]), static=True)
        strut = {"p1": res.p1[:, s], "p2": res.p2[:, s], "p3": res.p3[:, s],
                 "damper_stage": res.damper_stage[:, s].astype(float), "deflection": res.z[:, s],
                 "cavitating": res.cavitating[:, s].astype(float), "gas_temperature": res.gas_temperature[:, s]}
        for name, y in strut.items():
            path = f"{sig}/strut_{side}/{name}"
            rec.send_columns(path, indexes=[t], columns=rr.Scalars.columns(scalars=y))
            rec.log(path, rr.SeriesLines(colors=[col], names=[f"{label} {side} {name}"]), static=True)
    for k in range(res.pipe_reynolds.shape[1]):  # each pipe's flow and Reynolds number
        for name, y in (("flow", res.pipe_flow[:, k]), ("reynolds", res.pipe_reynolds[:, k])):
            path = f"{sig}/pipe_{k}/{name}"
            rec.send_columns(path, indexes=[t], columns=rr.Scalars.columns(scalars=y))
            rec.log(path, rr.SeriesLines(colors=[col], names=[f"{label} pipe {k} {name}"]), static=True)


def blueprint(labels: Iterable[str]):
    import rerun.blueprint as rrb

    labels = list(labels)

    def series(title, suffix):
        return rrb.TimeSeriesView(name=title, origin="/signals",
                                  contents=[f"/signals/{lab}/{suffix}" for lab in labels])

    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(name="Vehicles, seen from behind", origin="/world"),
            rrb.Vertical(
                series("Sprung roll angle [rad]", "body/roll_angle"),
                series("Sprung roll acceleration [rad/s²]", "body/roll_acceleration"),
                series("Sprung vertical acceleration [m/s²]", "body/vertical_acceleration"),
            ),
            rrb.Vertical(
                series("Left strut p1, p2, p3 [Pa]", "strut_left/p*"),
                series("Right strut p1, p2, p3 [Pa]", "strut_right/p*"),
                series("Damper stage", "strut_*/damper_stage"),
            ),
            column_shares=[2, 2, 2],
        ),
        collapse_panels=True,
    )


def record_runs(path, runs: Dict[str, Result], application: str) -> Path:
    """Write one .rrd with every run of ``runs`` (label -> Result), atomically."""
    import rerun as rr

    path = Path(path)
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(application)
        try:
            rec.save(str(tmp), default_blueprint=blueprint(runs))
            rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
            for i, (label, res) in enumerate(runs.items()):
                _log_run(rec, label, res, i)
            rec.flush()
        finally:
            # Close the file sink before atomic_path renames or deletes the file: a sink
            # left open by a failed run would write on into it from the SDK's thread.
            rec.disconnect()
    return path


def read_scalars(path) -> Dict[str, tuple]:
    """Read a recording back: entity path -> (time [s], values) of every scalar series,
    gathering all chunks of an entity (the SDK may split one over several)."""
    import rerun as rr

    parts: Dict[str, list] = {}
    for chunk in rr.chunk.RrdReader(str(path)).stream().to_chunks():
        batch = chunk.to_record_batch()
        names = batch.schema.names
        if "Scalars:scalars" not in names or "time" not in names:
            continue
        t = batch.column("time").cast("int64").to_numpy() * 1e-9
        v = np.array([row[0] for row in batch.column("Scalars:scalars").to_pylist()], dtype=float)
        parts.setdefault(chunk.entity_path, []).append((t, v))
    out = {}
    for entity, chunks in parts.items():
        t = np.concatenate([c[0] for c in chunks])
        v = np.concatenate([c[1] for c in chunks])
        order = np.argsort(t, kind="stable")
        out[entity] = (t[order], v[order])
    return out


def entity_paths(path) -> set:
    """Every entity path in a recording."""
    import rerun as rr

    return {chunk.entity_path for chunk in rr.chunk.RrdReader(str(path)).stream().to_chunks()}


def record_curves(path, curves: Dict[str, tuple], application: str, axis: str, scale: float) -> Path:
    """Characteristics (y against x, not against time) as scalar series on a sequence
    timeline ``axis`` holding round(x * scale): e.g. axis "frequency_mHz", scale 1000.
    curves: entity path -> (x, y, label, colour)."""
    import rerun as rr
    import rerun.blueprint as rrb

    path = Path(path)
    roots = sorted({e.split("/")[1] for e in curves if "/" in e})
    views = [rrb.TimeSeriesView(name=root.replace("_", " "), origin=f"/curves/{root}") for root in roots]
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(application)
        try:
            rec.save(str(tmp), default_blueprint=rrb.Blueprint(rrb.Grid(*views), collapse_panels=True))
            for entity, (x, y, label, col) in curves.items():
                seq = np.round(np.asarray(x, float) * scale).astype(np.int64)
                rec.send_columns(f"curves/{entity}", indexes=[rr.TimeColumn(axis, sequence=seq)],
                                 columns=rr.Scalars.columns(scalars=np.asarray(y, float)))
                rec.log(f"curves/{entity}", rr.SeriesLines(colors=[col], names=[label]), static=True)
            rec.flush()
        finally:
            rec.disconnect()  # as in record_runs
    return path


# -- the full vehicle ---------------------------------------------------------------------------
# world/<label>/{body, front_axle, rear_axle, struts}: x lateral (right), y forward, z up, as
# the roll-plane vehicles; signals/<label>/body/{bounce, pitch, roll, ...} and
# signals/<label>/<FL|FR|RL|RR>/{p1, p2, p3, deflection, tyre_force}.

FULL_SPACING = 4.0  # m between full vehicles placed side by side


def _quaternions(pitch, roll):
    """xyzw quaternions of pitch (about +x: lifts the front, +y) then roll (about -y: lifts +x)."""
    hp, hr = 0.5 * np.asarray(pitch), 0.5 * np.asarray(roll)
    qp = np.c_[np.sin(hp), np.zeros_like(hp), np.zeros_like(hp), np.cos(hp)]
    qr = np.c_[np.zeros_like(hr), -np.sin(hr), np.zeros_like(hr), np.cos(hr)]
    x1, y1, z1, w1 = qp.T
    x2, y2, z2, w2 = qr.T
    return np.c_[w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
                 w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2]


def record_full_runs(path, runs: Dict[str, "FullResult"], application: str) -> Path:
    """One .rrd with every full-vehicle run (label -> FullResult), atomically."""
    import rerun as rr
    import rerun.blueprint as rrb

    path = Path(path)
    labels = list(runs)
    bp = rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(name="Vehicles", origin="/world"),
        rrb.Vertical(*[rrb.TimeSeriesView(name=n, origin="/signals", contents=[f"/signals/{lab}/body/{s}" for lab in labels])
                       for n, s in (("Body bounce [m]", "bounce"), ("Body pitch [rad]", "pitch"), ("Body roll [rad]", "roll"))]),
        rrb.Vertical(*[rrb.TimeSeriesView(name=f"{st} chambers I, II and gas [Pa]", origin="/signals",
                                          contents=[f"/signals/{lab}/{st}/p*" for lab in labels]) for st in ("FL", "FR", "RL", "RR")]),
    ))
    with atomic_path(path) as tmp:
        rec = rr.RecordingStream(application)
        try:
            rec.save(str(tmp), default_blueprint=bp)
            rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
            for i, (label, res) in enumerate(runs.items()):
                _log_full_run(rec, label, res, i)
            rec.flush()
        finally:
            rec.disconnect()
    return path


def _log_full_run(rec, label, res, index):
    import rerun as rr

    t = rr.TimeColumn("time", duration=res.t)
    col = colour(label, index)
    base = f"world/{label}"
    veh = res.vehicle
    pos = veh.station_positions()  # (x forward, y right)
    wb = veh.wheelbase
    half = (float(np.abs(pos[:, 1]).max()) + 0.3, 0.5 * veh.body_length, 0.35)
    rec.log(base, rr.Transform3D(translation=[index * FULL_SPACING, 0.0, 0.0]), static=True)
    rec.log(f"{base}/body", rr.Boxes3D(half_sizes=[half], colors=[col], labels=[label], fill_mode="solid"), static=True)
    n = len(res.t)
    zero = np.zeros(n)
    a = pos[0, 0]
    cg_y = a - 0.5 * wb  # the c.g. forward of mid-wheelbase
    rec.send_columns(f"{base}/body", indexes=[t], columns=rr.Transform3D.columns(
        translation=np.c_[zero, zero + cg_y, BODY_HEIGHT + res.q[:, 0]], quaternion=_quaternions(res.q[:, 1], res.q[:, 2])))
    for k, (name, x) in enumerate((("front_axle", a), ("rear_axle", pos[2, 0]))):
        rec.log(f"{base}/{name}", rr.Boxes3D(half_sizes=[AXLE_HALF], colors=[(90, 90, 90)]), static=True)
        rec.send_columns(f"{base}/{name}", indexes=[t], columns=rr.Transform3D.columns(
            translation=np.c_[zero, zero + cg_y + x, res.q[:, 3 + 2 * k]], rotation_axis_angle=_rot(res.q[:, 4 + 2 * k])))
    strips = []
    for s in range(4):
        x, y = pos[s]
        k = s // 2
        bottom = np.c_[np.full(n, y), np.full(n, cg_y + x), res.q[:, 3 + 2 * k] + y * res.q[:, 4 + 2 * k]]
        top = np.c_[np.full(n, y), np.full(n, cg_y + x),
                    BODY_HEIGHT - 0.35 + res.q[:, 0] + x * res.q[:, 1] + y * res.q[:, 2]]
        strips.append(np.stack([bottom, top], axis=1))
    strips = np.stack(strips, axis=1)
    rec.send_columns(f"{base}/struts", indexes=[t],
                     columns=rr.LineStrips3D.columns(strips=strips.reshape(-1, 2, 3)).partition([4] * n))
    rec.log(f"{base}/struts", rr.LineStrips3D.from_fields(colors=[(60, 60, 60)], radii=[0.03]), static=True)
    sig = f"signals/{label}"
    body = {"bounce": res.q[:, 0], "pitch": res.q[:, 1], "roll": res.q[:, 2], "vertical_acceleration": res.qdd[:, 0]}
    for name, y in body.items():
        rec.send_columns(f"{sig}/body/{name}", indexes=[t], columns=rr.Scalars.columns(scalars=y))
        rec.log(f"{sig}/body/{name}", rr.SeriesLines(colors=[col], names=[f"{label} {name}"]), static=True)
    for s, st in enumerate(("FL", "FR", "RL", "RR")):
        for name, y in (("p1", res.p1[:, s]), ("p2", res.p2[:, s]), ("p3", res.p3[:, s]), ("deflection", res.z[:, s]),
                        ("tyre_force", res.tyre_force[:, s])):
            rec.send_columns(f"{sig}/{st}/{name}", indexes=[t], columns=rr.Scalars.columns(scalars=y))
            rec.log(f"{sig}/{st}/{name}", rr.SeriesLines(colors=[col], names=[f"{label} {st} {name}"]), static=True)
