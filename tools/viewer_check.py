#!/usr/bin/env python3
"""The real-viewer check (`make viewer-check`): runs every scenario that writes a recording
(short arguments where it has them: SCENARIOS), checks each recording's blueprint against
its data (hydrolink.output.view_check), and renders it in the Rerun viewer itself, headless
(Xvfb + Mesa's software Vulkan driver), twice:

  out/screenshots/<name>.png            as the recording opens (its first tab)
  out/screenshots/<name>_all_views.png  every view of the recording in one grid

and checks that each view's cell of the second screenshot is not blank: a plot or 3-D view
must hold coloured pixels (series and bodies are coloured, an empty plot's axes, grid and
time cursor are grey), a text view bright text below its title. Exit status 1 on any
problem. Needs `Xvfb` and the `rerun` CLI beside this Python (the Makefile installs both).

    python tools/viewer_check.py [--only NAME ...] [--out out/screenshots] [--display 98]
"""

from __future__ import annotations

import argparse
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Dict, List, Optional, Sequence, Tuple

ROOT = Path(__file__).resolve().parent.parent

#: Every scenario that writes a recording, with short arguments where it has them (the
#: recording test in tests/python/test_recording_views.py runs the same).
SCENARIOS: Dict[str, List[str]] = {
    "out_of_phase_bump": [],
    "in_phase_bump": ["--t-end", "2"],
    "right_wheel_step": ["--t-end", "2"],
    "steady_turn": ["--t-end", "4"],
    "lane_change": ["--t-end", "5"],
    "static_properties": [],
    "transmissibility": ["--points", "9"],
    "multistage_damper": [],
    "damper_comparison": [],
    "damper_transmissibility": ["--points", "9"],
    "random_road": ["--duration", "10"],
    "compressible_hydraulics": [],
    "harsh_events": ["--t-end", "1"],
    "optimize_ic": ["--designs", "6", "--cache", "{tmp}/optimize_ic.jsonl"],
    "full_vehicle": ["--manoeuvre", "lane-change"],
    "example_vehicles": ["--manoeuvre", "combined", "--duration", "4"],
    "self_levelling": ["--t-end", "6"],
}
GRID_COLUMNS = 5
#: Views in one all-views screenshot: more leave each cell too small for a flat line to
#: show (a 94-view grid drew constant series with no data pixels at all).
VIEWS_PER_PAGE = 60
WINDOW = (1600, 1000)
#: Fractions of the window (measured on rerun 0.41's screenshots): the top bar above the
#: viewport and the collapsed time panel below it.
TOP, BOTTOM = 0.036, 0.968


def run_scenario(name: str, rrd: Path, tmp: Path, python: str = sys.executable) -> None:
    args = [a.replace("{tmp}", str(tmp)) for a in SCENARIOS[name]]
    subprocess.run([python, str(ROOT / "scenarios" / f"{name}.py"), "--save", str(rrd), *args], check=True,
                   stdout=subprocess.DEVNULL)


def rerun_cli() -> str:
    cli = Path(sys.executable).parent / "rerun"
    return str(cli) if cli.exists() else (shutil.which("rerun") or "rerun")


def screenshot(files: Sequence[Path], png: Path, display: str, timeout: float = 300.0) -> None:
    """Render files (a recording, optionally a blueprint) in the viewer and save its screenshot."""
    env = dict(os.environ, DISPLAY=display, WGPU_BACKEND="vulkan")
    png.unlink(missing_ok=True)
    # --port auto: a viewer of its own; by default a second viewer streams its data into
    # one already running (another check, a person's viewer) and renders nothing itself.
    proc = subprocess.run([rerun_cli(), "--port", "auto", "--window-size", f"{WINDOW[0]}x{WINDOW[1]}", "--screenshot-to", str(png),
                           *map(str, files)], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                          timeout=timeout)
    if proc.returncode != 0 or not png.exists():
        raise RuntimeError(f"rerun --screenshot-to {png} failed ({proc.returncode}): {proc.stderr[-2000:]}")


def blank_views(png: Path, views: Sequence, columns: int = GRID_COLUMNS) -> List[str]:
    """Views whose grid cell of the all-views screenshot holds no data."""
    import numpy as np
    from PIL import Image

    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    h, w, _ = img.shape
    cols = min(columns, len(views))
    rows = -(-len(views) // cols)
    top, bottom = TOP * h, BOTTOM * h
    ch, cw = (bottom - top) / rows, w / cols
    s = w / WINDOW[0]  # pixels per point of the screenshot
    blank = []
    for i, v in enumerate(views):
        r, c = divmod(i, cols)
        y0, x0 = top + r * ch, c * cw
        if v.kind in ("TextDocument", "TextLog"):
            # Below the title (28 pt) and a text log's column header (30 pt more): bright text.
            skip = (28 + (30 if v.kind == "TextLog" else 0)) * s
            cell = img[int(y0 + skip):int(y0 + 0.97 * ch), int(x0 + 0.03 * cw):int(x0 + 0.97 * cw)]
            hits, need = int((cell.min(axis=2) > 150).sum()), 150
        else:
            # Series and bodies are coloured; axes, grid and time cursor grey. A 3-D view in a
            # small cell shows the vehicles small (its own camera is in the default layout).
            cell = img[int(y0 + 28 * s):int(y0 + 0.95 * ch), int(x0 + 0.06 * cw):int(x0 + 0.97 * cw)]
            sat = cell.max(axis=2) - cell.min(axis=2)
            hits = int(((sat > 60) & (cell.max(axis=2) > 90)).sum())
            if v.kind == "3D":  # small and far in a grid cell: its bodies or their light labels
                hits += int((cell.min(axis=2) > 180).sum())
            need = 30 if v.kind == "3D" else 150
        if hits < need:
            blank.append(f"{v.name!r} ({v.kind}, {hits} data pixels)")
    return blank


class Xvfb:
    """A virtual X server on a free display, stopped (by its own pid) on exit."""

    def __init__(self, display: int) -> None:
        while Path(f"/tmp/.X{display}-lock").exists():
            display += 1
        self.display = f":{display}"
        # A screen over twice the window (the viewer draws at 2 pixels per point here) keeps
        # the pointer, at the screen's centre, off the viewer: its tooltip would cover a plot.
        self.proc = subprocess.Popen(["Xvfb", self.display, "-screen", "0", "6600x4200x24", "-nolisten", "tcp",
                                      "-extension", "Composite"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for _ in range(100):
            if Path(f"/tmp/.X11-unix/X{display}").exists():
                return
            time.sleep(0.1)
        self.close()
        raise RuntimeError(f"Xvfb {self.display} did not start")

    def close(self) -> None:
        if self.proc.poll() is None:
            self.proc.terminate()
            try:
                self.proc.wait(10)
            except subprocess.TimeoutExpired:
                self.proc.kill()

    def __enter__(self) -> "Xvfb":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def check(name: str, out: Path, tmp: Path, display: str) -> Tuple[List[str], float]:
    from hydrolink.output import view_check

    t0 = time.perf_counter()
    rrd = tmp / f"{name}.rrd"
    run_scenario(name, rrd, tmp)
    found = [f"blueprint: {p}" for p in view_check.problems(rrd)]
    screenshot([rrd], out / f"{name}.png", display)
    total = len(view_check.layout(rrd).views)
    pages = -(-total // VIEWS_PER_PAGE)
    for page in range(pages):
        bp, views = view_check.all_views_blueprint(rrd, GRID_COLUMNS, page, VIEWS_PER_PAGE)
        tag = "" if pages == 1 else f"_{page + 1}"
        rbl = view_check.save_blueprint(bp, tmp / f"{name}_all_views{tag}.rbl", view_check.application_id(rrd))
        png = out / f"{name}_all_views{tag}.png"
        screenshot([rrd, rbl], png, display)
        found += [f"blank in the viewer: {v}" for v in blank_views(png, views)]
    size = rrd.stat().st_size / 1e6
    print(f"{name:<26} {total:3d} views  {size:6.1f} MB  {time.perf_counter() - t0:6.1f} s  "
          f"{'ok' if not found else str(len(found)) + ' problem(s)'}", flush=True)
    for p in found:
        print(f"    {p}", flush=True)
    return found, size


def main(argv: Optional[Sequence[str]] = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--only", action="append", choices=list(SCENARIOS), help="scenario to check (repeatable)")
    ap.add_argument("--out", type=Path, default=ROOT / "out" / "screenshots")
    ap.add_argument("--display", type=int, default=98, help="first X display number to try")
    args = ap.parse_args(argv)
    for tool in ("Xvfb",):
        if shutil.which(tool) is None:
            print(f"viewer check: {tool} not found (Debian: apt-get install xvfb mesa-vulkan-drivers)", file=sys.stderr)
            return 2
    args.out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    failed: Dict[str, List[str]] = {}
    with tempfile.TemporaryDirectory(prefix="hydrolink-viewer-check-") as d, Xvfb(args.display) as x:
        for name in args.only or SCENARIOS:
            found, _ = check(name, args.out, Path(d), x.display)
            if found:
                failed[name] = found
    print(f"viewer check: {len(args.only or SCENARIOS)} recordings in {time.perf_counter() - t0:.0f} s, "
          f"screenshots in {args.out}; {'all views draw data' if not failed else 'FAILED: ' + ', '.join(failed)}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
