"""What a recording's blueprint shows, read back from the .rrd itself: each view's entity
filter resolved against the logged entities the way the Rerun viewer (0.41) resolves it
(`+ /a/b` one entity, `+ /a/**` a subtree, `- ...` excluded, `$origin` substituted; no other
wildcard matches anything), on the timeline the blueprint opens on. Used by the recording
test (every view draws data, every logged series is in some view) and by
scenarios/../tools/viewer_check.py (the real viewer's screenshots)."""

from __future__ import annotations

import uuid
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Dict, List, Optional, Set, Tuple

from .._typing import PathLike

if TYPE_CHECKING:
    import rerun as rr
    import rerun.blueprint as rrb

# The blueprint's rows are Arrow values read back as Python (to_pylist()): strings, numbers,
# lists and bytes by component, so their values are typed Any.

#: ViewBlueprint:class_identifier -> the component a view of that class draws (None: any data).
DRAWS = {"TimeSeries": "Scalars:scalars", "TextDocument": "TextDocument:text", "TextLog": "TextLog:text", "3D": None}
CONTAINER_KINDS = {1: "Tabs", 2: "Horizontal", 3: "Vertical", 4: "Grid"}


@dataclass
class View:
    """One view of a recording's blueprint."""

    id: str
    kind: str
    name: str
    origin: str
    query: List[str]
    tab: str = ""  # the tab it is in ("" outside any)


@dataclass
class Entity:
    """What a recording holds at one entity path: its components, static or per timeline."""

    components: Set[str] = field(default_factory=set)
    timelines: Set[str] = field(default_factory=set)  # timelines with non-static rows
    static: bool = False


@dataclass
class Layout:
    """A recording's blueprint: its views in order, the time panel's timeline, the root
    container and every container's components."""

    views: List[View]
    timeline: Optional[str]
    root: str
    containers: Dict[str, Dict[str, Any]]


def _reader(path: PathLike) -> rr.chunk.RrdReader:
    import rerun as rr

    return rr.chunk.RrdReader(str(path))


def entities(path: PathLike) -> Dict[str, Entity]:
    """What the recording holds at each entity path."""
    out: Dict[str, Entity] = {}
    for chunk in _reader(path).stream().to_chunks():
        e = out.setdefault(chunk.entity_path, Entity())
        names = chunk.to_record_batch().schema.names
        e.components.update(n for n in names if ":" in n)
        if chunk.is_static:
            e.static = True
        else:
            e.timelines.update(chunk.timeline_names)
    return out


def layout(path: PathLike) -> Layout:
    """The default blueprint saved in the recording: its views (with the tab each is in),
    containers and the timeline the time panel opens on."""
    reader = _reader(path)
    stores = reader.blueprints()
    if not stores:
        raise ValueError(f"path: {path} holds no blueprint")
    rows: Dict[str, Dict[str, Any]] = {}
    for chunk in reader.stream(store=stores[0]).to_chunks():
        batch = chunk.to_record_batch()
        row = rows.setdefault(chunk.entity_path, {})
        for name in batch.schema.names:
            if ":" in name:
                values = [v for v in batch.column(name).to_pylist() if v is not None]
                if values:
                    row[name] = values[-1]
    views: Dict[str, View] = {}
    for ent, row in rows.items():
        if ent.startswith("/view/") and ent.count("/") == 2 and "ViewBlueprint:class_identifier" in row:
            query = rows.get(ent + "/ViewContents", {}).get("ViewContents:query", ["$origin/**"])
            views[ent[1:]] = View(ent[1:], _one(row["ViewBlueprint:class_identifier"]),
                                  _one(row.get("ViewBlueprint:display_name", "")),
                                  _one(row.get("ViewBlueprint:space_origin", "/")), list(query))
    containers = {ent[1:]: row for ent, row in rows.items() if ent.startswith("/container/")}
    root_bytes = rows.get("/viewport", {}).get("ViewportBlueprint:root_container")
    root = "container/" + str(_uuid(root_bytes)) if root_bytes is not None else ""
    ordered: List[View] = []

    def walk(node: str, tab: str) -> None:
        if node in views:
            views[node].tab = tab
            ordered.append(views[node])
            return
        c = containers.get(node, {})
        kind = CONTAINER_KINDS.get(_one(c.get("ContainerBlueprint:container_kind", 0)), "")
        for child in c.get("ContainerBlueprint:contents", []):
            name = _one(containers.get(child, {}).get("ContainerBlueprint:display_name", "")) if child in containers \
                else (views[child].name if child in views else "")
            walk(child, (name or child) if kind == "Tabs" else tab)

    walk(root, "")
    timeline = rows.get("/time_panel", {}).get("TimePanelBlueprint:timeline")
    return Layout(ordered, _one(timeline) if timeline is not None else None, root, containers)


def _one(v: Any) -> Any:
    return v[0] if isinstance(v, list) and len(v) == 1 else v


def _uuid(raw: Any) -> uuid.UUID:
    raw = raw[0] if isinstance(raw, list) and raw and isinstance(raw[0], list) else raw
    return uuid.UUID(bytes=bytes(raw))


def resolve(view: View, paths: Set[str]) -> Set[str]:
    """The entity paths a view's filter selects, as the viewer resolves them."""
    included: Set[str] = set()
    excluded: Set[str] = set()
    for line in view.query:
        for expr in line.splitlines():
            expr = expr.strip()
            if not expr:
                continue
            sign, expr = (expr[0], expr[1:].strip()) if expr[0] in "+-" else ("+", expr)
            expr = expr.replace("$origin", view.origin.rstrip("/") or "")
            if not expr.startswith("/"):
                expr = "/" + expr
            if expr.endswith("/**"):
                prefix = expr[:-3].rstrip("/")
                hit = {p for p in paths if p == prefix or p.startswith(prefix + "/") or prefix == ""}
            elif "*" in expr:
                hit = set()  # the viewer has no other wildcard: such a filter matches nothing
            else:
                hit = {expr} & paths
            (included if sign == "+" else excluded).update(hit)
    return included - excluded


def drawn(view: View, ents: Dict[str, Entity], timeline: Optional[str]) -> Set[str]:
    """The entities of a view that hold data it draws on the timeline the viewer shows."""
    comp = DRAWS.get(view.kind)
    out = set()
    for p in resolve(view, set(ents)):
        e = ents[p]
        if comp is None:
            if e.components:
                out.add(p)
        elif comp in e.components and (view.kind != "TimeSeries" or timeline is None or timeline in e.timelines):
            out.add(p)  # a plot draws only the series on the timeline shown; text also when static
    return out


def problems(path: PathLike) -> List[str]:
    """Every view that draws nothing, and every logged series that no view shows."""
    ents = entities(path)
    lay = layout(path)
    out = []
    if not lay.views:
        out.append("the blueprint has no views")
    shown: Set[str] = set()
    for v in lay.views:
        got = drawn(v, ents, lay.timeline)
        if v.kind not in DRAWS:
            out.append(f"view {v.name!r} ({v.kind}): a kind this check does not know")
        elif not got:
            out.append(f"view {v.name!r} ({v.kind}, tab {v.tab!r}) draws nothing: filter {v.query} "
                       f"on timeline {lay.timeline!r}")
        shown |= got
    for p, e in sorted(ents.items()):
        if "Scalars:scalars" in e.components and p not in shown:
            out.append(f"series {p} is in no view")
        if lay.timeline and "Scalars:scalars" in e.components and lay.timeline not in e.timelines:
            out.append(f"series {p} has no data on the timeline {lay.timeline!r} the viewer opens on")
    return out


def all_views_blueprint(path: PathLike, columns: int = 5, page: int = 0,
                        per_page: Optional[int] = None) -> Tuple[rrb.Blueprint, List[View]]:
    """A blueprint with every view of the recording's own side by side in one grid (tabs
    hide all but one): what the viewer check renders to see each view's pixels. With
    ``per_page``, only the views of page ``page`` (from 0) of that many: a grid of a hundred
    views leaves each too small to tell a flat line from an empty plot."""
    import rerun.blueprint as rrb

    lay = layout(path)
    if per_page is not None:
        lay.views = lay.views[page * per_page:(page + 1) * per_page]
    classes = {"TimeSeries": rrb.TimeSeriesView, "TextDocument": rrb.TextDocumentView, "TextLog": rrb.TextLogView,
               "3D": rrb.Spatial3DView}
    built = []
    for v in lay.views:
        kw: Dict[str, Any] = dict(name=v.name, origin=v.origin, contents=v.query)
        if v.kind == "TimeSeries":
            kw["plot_legend"] = rrb.PlotLegend(visible=False)
        built.append(classes[v.kind](**kw))
    cols = min(columns, len(built))
    panel = rrb.TimePanel(timeline=lay.timeline, state="collapsed", play_state="paused") if lay.timeline else \
        rrb.TimePanel(state="collapsed", play_state="paused")
    return rrb.Blueprint(rrb.Grid(*built, grid_columns=cols), panel, collapse_panels=True), lay.views


def save_blueprint(bp: Any, path: Any, application_id: str) -> Path:
    bp.save(application_id, str(path))
    return Path(path)


def application_id(path: Any) -> str:
    return str(_reader(path).recordings()[0].application_id)
