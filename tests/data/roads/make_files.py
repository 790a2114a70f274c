"""Writes the small measured-input files the tests read (run from anywhere; the files are
committed, this script says how they were made). Every file is written by hand here, not
by a library, so a reader is checked against a file it did not write.

- sine_lrfi.crg / sine_ldfi.crg: an OpenCRG surface on a straight reference line, 40 m at
  0.5 m, nine long sections from v = -1.6 m (right) to +1.6 m (left) at 0.4 m, with
  z(u, v) = 0.01 sin(2 pi u / 8) + 0.005 v [m] (bilinear interpolation is exact in v).
  Nine channels do not fit one 80-byte LRFI record (8 values), so every row wraps: the
  reader must follow the records, not the lines. LDFI: 4 values per record.
- road_distance.csv: x [m], left [mm], right [mm]; road_time.csv: t [s], left [m], right [m].
- manoeuvre.csv: t [s], a_x [m/s^2], a_y [g].
"""

import math
import pathlib

HERE = pathlib.Path(__file__).parent


def z(u: float, v: float) -> float:
    return 0.01 * math.sin(2 * math.pi * u / 8.0) + 0.005 * v


def crg(fmt: str) -> str:
    width, per_record = (10, 8) if fmt == "LRFI" else (20, 4)
    vs = [-1.6 + 0.4 * j for j in range(9)]
    us = [0.5 * i for i in range(81)]
    head = ["$CT", f"hydrolink test surface ({fmt}): z = 0.01 sin(2 pi u / 8) + 0.005 v [m]",
            "$ROAD_CRG", "REFERENCE_LINE_START_U   = 0.0", "REFERENCE_LINE_END_U     = 40.0",
            "REFERENCE_LINE_INCREMENT = 0.5", "LONG_SECTION_V_RIGHT     = -1.6",
            "LONG_SECTION_V_LEFT      = 1.6", "LONG_SECTION_V_INCREMENT = 0.4", "$",
            "$KD_Definition", f"#:{fmt}"]
    head += [f"D:long section {j + 1},m          ! v = {v:+.1f} m" for j, v in enumerate(vs)]
    head += ["$", "$$$$"]
    rows = []
    for u in us:
        vals = [f"{z(u, v):{width}.{7 if width == 10 else 15}f}"[:width] for v in vs]
        for k in range(0, len(vals), per_record):
            rows.append("".join(vals[k:k + per_record]))
    return "\n".join(head + rows) + "\n"


def main() -> None:
    for fmt in ("LRFI", "LDFI"):
        (HERE / f"sine_{fmt.lower()}.crg").write_text(crg(fmt))
    xs = [0.25 * i for i in range(401)]  # 100 m
    lines = ["x [m], left [mm], right [mm]"]
    lines += [f"{x:g}, {1e3 * 0.02 * math.sin(2 * math.pi * x / 10):.6f}, {1e3 * 0.01 * math.sin(2 * math.pi * x / 5):.6f}"
              for x in xs]
    (HERE / "road_distance.csv").write_text("\n".join(lines) + "\n")
    ts = [0.01 * i for i in range(201)]
    lines = ["# a 2 s record", "t [s], left [m], right [m]"]
    lines += [f"{t:g}, {0.05 * (t > 0.5):g}, {0.0:g}" for t in ts]
    (HERE / "road_time.csv").write_text("\n".join(lines) + "\n")
    lines = ["t [s], a_x [m/s^2], a_y [g]"]
    lines += [f"{t:g}, {(-2.0 if t > 1.0 else 0.0):g}, {0.3 * math.sin(2 * math.pi * 0.5 * t):.6f}" for t in ts]
    (HERE / "manoeuvre.csv").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
