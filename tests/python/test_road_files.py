"""Measured inputs from files (issue 16, part 3): road profiles from CSV and OpenCRG, a
measured profile's ISO 8608 class, manoeuvres from CSV; bad files are ValueErrors that
name the file, the line and what was expected."""

import math
import pathlib
import pickle

import numpy as np
import pytest

import hydrolink as hl

DATA = pathlib.Path(__file__).resolve().parents[1] / "data" / "roads"


def _z(u, v):  # the surface tests/data/roads/make_files.py wrote
    return 0.01 * np.sin(2 * np.pi * u / 8.0) + 0.005 * v


# -- CSV road profiles -------------------------------------------------------------------------

def test_a_distance_csv_in_mm_is_metres_met_at_the_speed():
    p = hl.roads.load_csv(DATA / "road_distance.csv")
    assert p.kind == "distance" and p.abscissa[-1] == 100.0
    x = p.abscissa
    np.testing.assert_allclose(p.left, 0.02 * np.sin(2 * np.pi * x / 10), atol=1e-9)  # file in mm
    np.testing.assert_allclose(p.right, 0.01 * np.sin(2 * np.pi * x / 5), atol=1e-9)
    road = hl.roads.from_csv(DATA / "road_distance.csv", speed=10.0)
    (left, right), _ = road(2.5)  # 25 m at 10 m/s, a sample
    assert left == pytest.approx(0.02 * math.sin(2 * math.pi * 2.5), abs=1e-12)
    assert right == pytest.approx(0.01 * math.sin(2 * math.pi * 5.0), abs=1e-12)
    assert pickle.loads(pickle.dumps(road))(2.5) == road(2.5)  # it goes to Dask workers
    with pytest.raises(ValueError, match="speed: a distance profile needs the vehicle speed"):
        p.to_input()


def test_a_time_csv_with_comments_and_a_run_on_it():
    p = hl.roads.load_csv(DATA / "road_time.csv")
    assert p.kind == "time" and p.abscissa[-1] == pytest.approx(2.0)
    with pytest.raises(ValueError, match="is a time record; expected None"):
        p.to_input(speed=20.0)
    res = hl.simulate(hl.preset("IC-3"), road=p.to_input(), t_end=2.0)
    assert res.road[:, 0].max() == pytest.approx(0.05) and np.abs(res.road[:, 1]).max() == 0.0
    assert np.abs(res.roll).max() > 1e-4  # a one-sided step rolls the body


def test_units_given_as_arguments(tmp_path):
    f = tmp_path / "r.csv"
    f.write_text("distance, left, right\n0, 0, 0\n1000, 10, -10\n")
    p = hl.roads.load_csv(f, units={"distance": "mm", "left": "mm", "right": "mm"})
    assert p.abscissa[-1] == 1.0 and p.left[-1] == pytest.approx(0.01) and p.right[-1] == pytest.approx(-0.01)
    with pytest.raises(ValueError, match=r"line 1, column 2: column 'left' has no unit"):
        hl.roads.load_csv(f, units={"distance": "m"})
    with pytest.raises(ValueError, match=r"units: unknown column 'lefft'"):
        hl.roads.load_csv(f, units={"lefft": "m"})


@pytest.mark.parametrize("text, message", [
    ("", r"empty; expected a header line"),
    ("x [m], left [m], right [m]\n0, 0, 0\n", r"1 data rows; expected at least 2"),
    ("x [m], left [m], right [m]\n0, 0, 0\n1, 0\n", r"line 3: 2 values; expected 3"),
    ("x [m], left [m], right [m]\n0, 0, 0\n1, 0, abc\n", r"line 3: column 'right \[m\]': 'abc' is not a number"),
    ("x [m], left [m], right [m]\n0, 0, 0\n1, nan, 0\n", r"line 3: column 'left \[m\]': 'nan'; expected a finite"),
    ("x [m], left [m], right [m]\n0, 0, 0\n2, 0, 0\n1, 0, 0\n", r"line 4: column 'x': 1.0 after 2.0 \(line 3"),
    ("x [m], left [furlong], right [m]\n0, 0, 0\n1, 0, 0\n", r"line 1, column 2 \('left'\): unknown unit 'furlong'"),
    ("x [m], left [s], right [m]\n0, 0, 0\n1, 0, 0\n", r"column 'left' in 's' is a time; expected a length"),
    ("x [m], left [m], rigth [m]\n0, 0, 0\n1, 0, 0\n", r"line 1, column 3: unknown column 'rigth \[m\]'"),
    ("x [m], left [m]\n0, 0\n1, 0\n", r"columns 'x', 'left'; expected one of"),
    ("x [m], t [s], left [m], right [m]\n0, 0, 0, 0\n1, 1, 0, 0\n", r"columns 'x', 't', 'left', 'right'; expected one"),
])
def test_bad_csv_files_name_the_file_line_and_what_was_expected(tmp_path, text, message):
    f = tmp_path / "bad.csv"
    f.write_text(text)
    with pytest.raises(ValueError, match=message) as err:
        hl.roads.load_csv(f)
    assert str(f) in str(err.value)


def test_a_spreadsheet_byte_order_mark_and_a_profile_made_by_hand(tmp_path):
    f = tmp_path / "excel.csv"
    f.write_bytes("\ufefft [s], left [m], right [m]\r\n0, 0, 0\r\n1, 0.01, 0\r\n".encode("utf-8"))
    assert hl.roads.load_csv(f).kind == "time"
    with pytest.raises(ValueError, match="kind: expected 'distance' or 'time'"):
        hl.roads.RoadProfile(np.arange(3.0), np.zeros(3), np.zeros(3), "space")
    with pytest.raises(ValueError, match=r"right: expected a 1-D array as long as abscissa \(3,\), got shape \(2,\)"):
        hl.roads.RoadProfile(np.arange(3.0), np.zeros(3), np.zeros(2), "time")


def test_a_missing_or_binary_file(tmp_path):
    with pytest.raises(ValueError, match="path: no such file"):
        hl.roads.load_csv(tmp_path / "none.csv")
    f = tmp_path / "bin.csv"
    f.write_bytes(b"\xff\xfe\x00x")
    with pytest.raises(ValueError, match="not a UTF-8 text file"):
        hl.roads.load_csv(f)


# -- OpenCRG -----------------------------------------------------------------------------------

@pytest.mark.parametrize("name, tol", [("sine_lrfi.crg", 1e-7), ("sine_ldfi.crg", 1e-14)])
def test_crg_ascii_files_written_by_hand_are_read_right(name, tol):
    pytest.importorskip("pyopencrg")
    # nine channels wrap every row over two LRFI records (8 values of 10 characters) and
    # three LDFI records (4 of 20), and negative values run into their neighbours
    p = hl.roads.load_crg(DATA / name, offsets=(1.03, -0.75))
    u = p.abscissa
    np.testing.assert_allclose(u, np.arange(81) * 0.5)
    np.testing.assert_allclose(p.left, _z(u, 1.03), atol=tol)
    np.testing.assert_allclose(p.right, _z(u, -0.75), atol=tol)
    q = hl.roads.load_crg(DATA / name, increment=0.25)  # between the grid's nodes: linear along u
    mid = q.left[1::2]
    np.testing.assert_allclose(mid, 0.5 * (_z(u[:-1], 1.03) + _z(u[1:], 1.03)), atol=tol)
    road = hl.roads.from_crg(DATA / name, speed=20.0)
    (left, right), _ = road(1.0)  # u = 20 m
    assert left == pytest.approx(_z(20.0, 1.03), abs=tol) and right == pytest.approx(_z(20.0, -1.03), abs=tol)


def test_bad_crg_files_and_offsets(tmp_path):
    pytest.importorskip("pyopencrg")
    text = (DATA / "sine_lrfi.crg").read_text()
    cases = {"truncated": (text[:1500], r"header u range gives 81 cross sections but the file has 9"),
             "format": (text.replace("#:LRFI", "#:LXXX"), r"data format 'LXXX' is not supported"),
             "junk": ("hello\n", r"no \$KD_DEFINITION block"),
             "missing": (text.replace("\n 0.0080000\n", "\n *missing*\n"), r"the left track has no elevation at u = 0 m")}
    for label, (body, message) in cases.items():
        f = tmp_path / f"{label}.crg"
        f.write_text(body)
        with pytest.raises(ValueError, match=message) as err:
            hl.roads.load_crg(f, offsets=(1.6, -1.6))
        assert str(f) in str(err.value), label
    with pytest.raises(ValueError, match=r"offsets\[0\] \(left\): 2.0 m; expected within the surface's width \[-1.6, 1.6\]"):
        hl.roads.load_crg(DATA / "sine_ldfi.crg", offsets=(2.0, -1.0))
    with pytest.raises(ValueError, match=r"increment: -1.0; expected a number in \(0, 40\]"):
        hl.roads.load_crg(DATA / "sine_ldfi.crg", increment=-1.0)
    with pytest.raises(ValueError, match="path: no such file"):
        hl.roads.load_crg(tmp_path / "none.crg")


# -- ISO 8608 classification -------------------------------------------------------------------

def _corner_fit(n):
    """Gd(n0), w of the generator's own spectrum Gd(n0) n0^2 / (n^2 + n_c^2) fitted on the
    bands that were fitted: what the estimator should find, corner and all."""
    g = hl.roads.ISO_N0**2 / (n**2 + hl.roads.ISO_CUTOFF**2)
    slope, intercept = np.polyfit(np.log10(n / hl.roads.ISO_N0), np.log10(g), 1)
    return 10**intercept, -slope


@pytest.mark.parametrize("road", list("ABCDE"))
def test_generated_iso_roads_are_classified_back(road):
    t, x = hl.roads.profile(road, speed=20.0, duration=250.0, dt=1e-3, seed=7)  # 5 km
    fit = hl.roads.iso8608_class((t, x), speed=20.0)
    assert fit.letter == road
    gd, w = _corner_fit(fit.n)
    assert fit.gd_n0 == pytest.approx(hl.roads.ISO_8608[road] * gd, rel=0.08)
    assert fit.waviness == pytest.approx(w, abs=0.05)
    assert fit.gd_n0 == pytest.approx(hl.roads.ISO_8608[road], rel=0.15)  # the nominal class value
    assert fit.waviness == pytest.approx(2.0, abs=0.1)
    assert fit.n.min() < 0.02 and fit.n.max() > 2.0  # the standard band


def test_a_power_law_of_another_waviness_is_fitted():
    # Gd(n) = 1e-4 (n / n0)^-2.5 synthesised by random phases on 4 km at 5 cm
    rng = np.random.default_rng(3)
    ds, m = 0.05, 80000
    n = np.fft.rfftfreq(m, ds)
    amp = np.zeros_like(n)
    amp[1:] = np.sqrt(1e-4 * (n[1:] / 0.1) ** -2.5 * n[1] / 2) * m  # one-sided PSD -> rfft amplitude
    z = np.fft.irfft(amp * np.exp(2j * np.pi * rng.random(n.size)), n=m)
    fit = hl.roads.iso8608_class((np.arange(m) * ds, z))
    assert fit.waviness == pytest.approx(2.5, abs=0.05)
    assert fit.gd_n0 == pytest.approx(1e-4, rel=0.1) and fit.letter == "B"


def test_classification_of_a_profile_object_and_bad_arguments():
    t, left, right = hl.roads.two_track_profile("C", speed=20.0, duration=120.0, seed=2)
    p = hl.roads.RoadProfile(t * 20.0, left, right, "distance")
    assert hl.roads.iso8608_class(p, track="right").letter == "C"
    assert hl.roads.iso8608_class(hl.roads.RoadProfile(t, left, right, "time"), speed=20.0).letter == "C"
    with pytest.raises(ValueError, match="track: expected 'left' or 'right'"):
        hl.roads.iso8608_class(p, track="middle")
    with pytest.raises(ValueError, match="a time record needs the speed"):
        hl.roads.iso8608_class(hl.roads.RoadProfile(t, left, right, "time"))
    with pytest.raises(ValueError, match="expected at least 4"):
        hl.roads.iso8608_class((np.arange(30) * 0.1, np.sin(np.arange(30))))
    with pytest.raises(ValueError, match="band: expected"):
        hl.roads.iso8608_class(p, band=(1.0, 0.1))


# -- manoeuvres --------------------------------------------------------------------------------

def test_a_manoeuvre_csv_with_a_y_in_g():
    m = hl.manoeuvre_from_csv(DATA / "manoeuvre.csv")
    assert m.longitudinal is not None and m.lateral is not None
    assert m.longitudinal(1.5) == -2.0 and m.longitudinal(0.5) == 0.0
    assert m.lateral(0.5) == pytest.approx(0.3 * hl.G, rel=1e-6)  # sin(pi/2) in g
    res = hl.simulate(hl.preset("IC-3"), lateral=m.lateral, t_end=2.0)
    assert np.abs(res.roll).max() > 1e-3


def test_a_manoeuvre_with_one_channel_and_bad_ones(tmp_path):
    f = tmp_path / "m.csv"
    f.write_text("time [ms], a_y\n0, 0\n500, 1\n")
    m = hl.manoeuvre_from_csv(f, units={"a_y": "m/s^2"})
    assert m.longitudinal is None and m.lateral is not None and m.lateral(0.5) == 1.0
    f.write_text("t [s], a_z [m/s^2]\n0, 0\n1, 1\n")
    with pytest.raises(ValueError, match=r"line 1, column 2: unknown column 'a_z \[m/s\^2\]'"):
        hl.manoeuvre_from_csv(f)
    f.write_text("t [s], a_y [mm]\n0, 0\n1, 1\n")
    with pytest.raises(ValueError, match=r"column 'a_y' in 'mm' is a length; expected an? acceleration"):
        hl.manoeuvre_from_csv(f)
    f.write_text("t [s]\n0\n1\n")
    with pytest.raises(ValueError, match=r"expected 't' \(or 'time'\) and at least one of 'a_x', 'a_y'"):
        hl.manoeuvre_from_csv(f)


def test_a_header_unit_that_disagrees_with_the_data_warns_at_file_line_and_column(tmp_path: pathlib.Path) -> None:
    """The new user's road CSVs: a header saying [m] over millimetre elevations, and an
    ``x [mm]`` column over metres (a 100 m road read as 0.1 m: a run of a few ms). Each
    gives a ModelValidityWarning naming the file, the line and the column."""
    x = np.arange(0.0, 100.0, 0.1)
    z_mm = 5.0 * np.sin(x)
    mm_as_m = tmp_path / "mm_as_m.csv"
    mm_as_m.write_text("x [m], left [m], right [m]\n" + "".join(f"{a:.1f},{b:.4f},{b:.4f}\n" for a, b in zip(x, z_mm)))
    with pytest.warns(hl.ModelValidityWarning) as record:
        hl.roads.load_csv(mm_as_m)
    messages = [str(w.message) for w in record]
    assert any(m.startswith(f"{mm_as_m}:") and ": left: elevation off its straight grade" in m and "is the unit right?"
               in m for m in messages), messages
    m_as_mm = tmp_path / "m_as_mm.csv"
    m_as_mm.write_text("x [mm], left [mm], right [mm]\n" + "".join(f"{a:.1f},{b:.4f},{b:.4f}\n" for a, b in zip(x, z_mm)))
    with pytest.warns(hl.ModelValidityWarning) as record:
        hl.roads.load_csv(m_as_mm)
    messages = [str(w.message) for w in record]
    assert any(m.startswith(f"{m_as_mm}:{len(x) + 1}: x spans = 0.0999 m") for m in messages), messages
