"""Design search for the interconnected strut (thesis Sec. 6.4's "optimal design"): sample
designs, keep those meeting the constraints, and find the Pareto front of ride comfort vs
roll vs road holding. Evaluations run on hl.run_batch (or Dask) and are cached on disk, so
an interrupted search resumes where it stopped."""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from .. import excitation
from ..analysis import roads
from ..analysis.static import static_properties
from ..batch import JobError, run_batch
from ..config import Config
from .presets import preset
from ..dampers import MultiStageDamper
from ..analysis.metrics import ride_metrics
from ..batch import BatchResult, Job
from ..simulation import Result

if TYPE_CHECKING:
    from dask.distributed import Client

#: One design's row (a line of the JSON cache): "key", the design variables, the metrics,
#: "error" when it failed, "feasible".
Row = Dict[str, Union[float, str, bool]]


def number(row: Row, key: str, default: float = math.inf) -> float:
    """A row's number under ``key`` (``default`` when absent)."""
    v = row.get(key, default)
    if isinstance(v, str):
        raise ValueError(f"row {row.get('key')!r}: {key} is {v!r}, expected a number")
    return float(v)

#: Search ranges: name -> (low, high). p_0 follows from the load (the design carries the body
#: at design height), so it is not searched.
BOUNDS = {
    "head_area": (0.018, 0.034),  # m^2, A_2
    "area_ratio": (3.0, 10.0),  # -, beta = A_2 / A_1
    "gas_volume": (0.004, 0.010),  # m^3, v_0
    "stage1_area": (1.2e-4, 4e-4),  # m^2, a_1 of the multi-stage damper
    "tuning": (0.6, 1.6),  # -, delta
    "pipe_diameter": (0.02, 0.04),  # m
}


def design_config(x: Dict[str, float], base: Optional[Config] = None) -> Config:
    """A roll-interconnected design from the search variables; p_0 set so the struts carry
    the body at design height (eq 3.2: W = 2 N_u (p_0 - p_a) A_r)."""
    base = base or preset("IC-3")
    a2 = x["head_area"]
    a1 = a2 / x["area_ratio"]
    load = base.sprung_mass * base.gravity
    p0 = base.atmospheric_pressure + load / (2 * base.struts_per_side * (a2 - a1))
    return base.replace(name="design", head_area=a2, rod_side_area=a1, gas_volume=x["gas_volume"], static_pressure=p0,
                        orifice_area=x["stage1_area"], pipe_diameter=x["pipe_diameter"],
                        damper=MultiStageDamper(stage1_area=x["stage1_area"], tuning=x["tuning"],
                                                open_area=max(6.1e-4, 1.5 * x["stage1_area"])))


def steady_roll(cfg: Config, ay: float = 2.5) -> float:
    """Steady sprung roll [rad] under a_y (linear static solution, gravity term included)."""
    lin = cfg.model.linearize(True)
    return float(np.linalg.solve(np.asarray(lin.stiffness), np.asarray(lin.lateral) * ay)[1])


def sample(n: int, seed: int = 0) -> List[Dict[str, float]]:
    """n designs by Latin hypercube sampling of BOUNDS (seeded)."""
    rng = np.random.default_rng(seed)
    out = []
    cols = {k: (rng.permutation(n) + rng.random(n)) / n for k in BOUNDS}
    for i in range(n):
        out.append({k: float(lo + (hi - lo) * cols[k][i]) for k, (lo, hi) in BOUNDS.items()})
    return out


def _key(x: Dict[str, float], road: str, speed: float, duration: float, seed: int) -> str:
    blob = json.dumps({"x": x, "road": road, "speed": speed, "duration": duration, "seed": seed}, sort_keys=True)
    return hashlib.sha256(blob.encode()).hexdigest()[:16]


def evaluate(designs: Sequence[Dict[str, float]], cache: Optional[Path] = None, road: str = "asphalt",
             speed: float = 20.0, duration: float = 20.0, seed: int = 1, roll_limit: float = 0.045,
             space_limit: float = 0.08, progress: Optional[bool] = None,
             client: Optional[Client] = None) -> List[Row]:
    """Metrics of every design (cached by design and road in ``cache``, a JSON-lines file):
    weighted RMS vertical acceleration (comfort), RMS dynamic tyre load (holding), steady
    roll under 2.5 m/s^2, peak working space, and whether the constraints hold."""
    done: Dict[str, Row] = {}
    if cache is not None and Path(cache).exists():
        for line in Path(cache).read_text().splitlines():
            if line.strip():
                cached: Row = json.loads(line)
                done[str(cached["key"])] = cached
    t, x = roads.profile(road, speed, duration, 1e-3, seed=seed)
    profile = excitation.sampled_road(t, x, x)
    todo: List[Tuple[Row, Job]] = []
    rows: List[Row] = []
    for d in designs:
        k = _key(d, road, speed, duration, seed)
        if k in done:
            rows.append(done[k])
            continue
        row: Row = {"key": k, **d}
        try:
            cfg = design_config(d)
            row["static_pressure"] = float(cfg.side("static_pressure")[0])
            row["steady_roll"] = abs(steady_roll(cfg))
            row["suspension_rate"] = static_properties(cfg).suspension_rate
            todo.append((row, dict(config=cfg, road=profile, t_end=duration, dt=2e-3)))
        except ValueError as e:
            row["error"] = str(e)
        rows.append(row)
    if todo:
        if client is not None:
            from ..distributed import run_batch as dask_batch

            df = dask_batch([j for _, j in todo], metrics=_ride, client=client, progress=progress)
            metrics: Sequence[Union[BatchResult, None]] = [
                None if r.get("error") else {str(k): float(r[k]) for k in df.columns if k != "error"}
                for _, r in df.iterrows()]  # an "error" column only if a job failed
        else:
            metrics = run_batch([j for _, j in todo], progress=progress, metrics=_ride)
        new = []
        for (row, _), m in zip(todo, metrics):
            if isinstance(m, dict):
                row.update(m)
            else:
                row["error"] = m.message if isinstance(m, JobError) else "failed"
            new.append(row)
        if cache is not None:
            Path(cache).parent.mkdir(parents=True, exist_ok=True)
            with open(cache, "a") as f:  # append-only: a partial run keeps what it finished
                for row in new:
                    f.write(json.dumps(row) + "\n")
    for row in rows:
        row["feasible"] = ("error" not in row and number(row, "steady_roll") <= roll_limit
                           and number(row, "peak_working_space") <= space_limit)
    return rows


def _ride(res: Result) -> Dict[str, float]:
    m = ride_metrics(res, skip=2.0)
    return {k: m[k] for k in ("weighted_rms_vertical", "rms_dynamic_tyre_load", "peak_working_space")}


OBJECTIVES = ("weighted_rms_vertical", "steady_roll", "rms_dynamic_tyre_load")


def pareto(rows: Sequence[Row], objectives: Sequence[str] = OBJECTIVES) -> List[Row]:
    """The feasible rows no other feasible row beats in every objective (all minimised)."""
    feas = [r for r in rows if r.get("feasible")]
    front = []
    for r in feas:
        dominated = any(all(number(o, k) <= number(r, k) for k in objectives)
                        and any(number(o, k) < number(r, k) for k in objectives)
                        for o in feas if o is not r)
        if not dominated:
            front.append(r)
    return sorted(front, key=lambda r: number(r, objectives[0]))
