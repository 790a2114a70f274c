"""The measured force-velocity damper, hl.TableDamper: its checks, its use wherever a damper
is (Config, per-strut pairs, hl.Strut, vehicle files, CSV), runs at both fidelities, and a
table of the multi-stage damper's own steady curve responding as the multi-stage damper."""

from __future__ import annotations

import re

import dataclasses
from pathlib import Path

import numpy as np
import pytest

import hydrolink as hl
from hydrolink.analysis.static import damper_characteristic

#: An example curve (not a measurement): rebound > 0, digressive, 0 at rest.
V = (-1.0, -0.5, -0.25, -0.1, 0.0, 0.1, 0.25, 0.5, 1.0)
F = (-20e3, -12e3, -7e3, -3e3, 0.0, 4.5e3, 10e3, 17e3, 28e3)


def test_bad_tables_are_value_errors_naming_the_field() -> None:
    cases = [(dict(velocity=(-1, 0.5, 0.2), force=(-1, 1, 2)), r"damper\.velocity\[2\]: expected > damper\.velocity\[1\] = 0\.5 \(strictly increasing\), got 0\.2"),
             (dict(velocity=(-1, 0, 1), force=(-1, 2, 2)), r"damper\.force\[2\]: expected > damper\.force\[1\] = 2"),
             (dict(velocity=(0.1, 1), force=(1, 2)), r"damper\.velocity\[0\]: expected < 0 \(the table must reach compression"),
             (dict(velocity=(-1, 1), force=(1,)), r"damper\.force \(number of samples\): expected as many as damper\.velocity \(2\), got 1"),
             (dict(velocity=(-1, "x", 1), force=(1, 2, 3)), r"damper\.velocity\[1\]: expected a finite number, got 'x'"),
             (dict(velocity=(-1, float("nan"), 1), force=(1, 2, 3)), r"damper\.velocity\[1\]: expected a finite number, got nan"),
             (dict(velocity="fast", force=(1, 2)), r"damper\.velocity: expected a sequence of numbers")]
    for kw, msg in cases:
        with pytest.raises(ValueError, match=msg):
            hl.TableDamper(**kw)  # type: ignore[arg-type]


def test_accepted_wherever_a_damper_is() -> None:
    t = hl.TableDamper(velocity=np.array(V), force=list(F))  # type: ignore[arg-type]
    assert t.velocity == V and t.force == F and hash(t) == hash(hl.TableDamper(velocity=V, force=F))
    cfg = hl.preset("IC-3").replace(damper=t)
    assert cfg.damper == t
    pair = hl.preset("IC-3").replace(damper=(t, "multistage"))
    assert pair.damper == (t, hl.MultiStageDamper())
    assert hl.Strut(damper=t).damper == t


@pytest.mark.parametrize("fidelity", ["incompressible", "compressible"])
def test_roll_plane_and_full_vehicle_run_with_a_table(fidelity: str) -> None:
    t = hl.TableDamper(velocity=V, force=F)
    cfg = hl.preset("IC-3").replace(damper=t)
    road = hl.excitation.half_sine(0.02, 0.2, 0.1, wheels="left")
    res = hl.simulate(cfg, road=road, t_end=1.5, dt=2e-3, fidelity=fidelity)
    fixed = hl.simulate(hl.preset("IC-3"), road=road, t_end=1.5, dt=2e-3, fidelity=fidelity)
    assert np.isfinite(res.roll).all() and np.abs(res.roll).max() > 0
    # Another damper than the fixed orifice, reported as stage 1.
    assert not np.allclose(res.roll, fixed.roll, rtol=1e-3, atol=1e-6)
    assert (res.damper_stage == 1).all()
    strut = hl.Strut.from_config(hl.preset("IC-3"), 0)
    vehicle = hl.FullVehicle.from_roll_plane(hl.preset("IC-3"), layout="roll", axles=(
        hl.Axle(strut=strut), hl.Axle(strut=dataclasses.replace(strut, damper=t))))  # the table on the rear axle
    full = hl.simulate(vehicle, road=road, speed=10.0, t_end=1.5, dt=2e-3, fidelity=fidelity)
    assert np.isfinite(full.roll).all() and np.abs(full.roll).max() > 0


def test_the_multistage_curve_as_a_table_responds_as_the_multistage_damper() -> None:
    base = hl.preset("IC-3").replace(orifice_area=2e-4)
    ms = base.replace(damper="multistage")
    # The valve's curve on the dyno: the same strut unconnected (chamber I vented), bounce.
    v = np.concatenate([-np.geomspace(1.5, 1e-3, 40), [0.0], np.geomspace(1e-3, 1.5, 40)])
    curve = damper_characteristic(ms.replace(layout="unconnected"), v, mode="bounce")
    table = base.replace(damper=hl.TableDamper(velocity=tuple(v), force=tuple(curve.force)))
    road = hl.excitation.half_sine(0.02, 0.2, 0.1, wheels="left")
    for fidelity in ("incompressible", "compressible"):
        a = hl.simulate(ms, road=road, t_end=2.0, dt=2e-3, fidelity=fidelity)
        b = hl.simulate(table, road=road, t_end=2.0, dt=2e-3, fidelity=fidelity)
        for name in ("roll", "bounce"):
            x, y = getattr(a, name), getattr(b, name)
            err = np.abs(x - y).max() / np.abs(x).max()
            print(f"{fidelity} {name}: peak {np.abs(x).max():.4g}, max |table - multistage| / peak = {err:.2%}")
            # Measured (81 samples, denser at low speed as a dyno's): incompressible 0.51 % roll,
            # 0.46 % bounce; compressible 1.5 %, 0.9 %, where the multi-stage orifice is blended
            # to laminar flow near zero drop and the table is not. (61 evenly spaced samples:
            # 22 %: the table's slope at v = 0 then damps the small motions the orifice does not.)
            assert err < (0.01 if fidelity == "incompressible" else 0.02)


def test_vehicle_files_read_and_write_a_table(tmp_path: Path) -> None:
    t = hl.TableDamper(velocity=V, force=F)
    truck = hl.load_vehicle(Path(hl.__file__).parent / "vehicles" / "truck.toml")
    front, rear = truck.axles
    v = truck.replace(axles=(front, dataclasses.replace(rear, strut=dataclasses.replace(rear.strut, damper=t))))
    path = tmp_path / "v.toml"
    hl.save_vehicle(v, path)
    assert 'type = "table"' in path.read_text()
    assert hl.load_vehicle(path) == v
    for cfg in (hl.preset("IC-3").replace(damper=t), hl.preset("IC-3").replace(damper=(t, "fixed"))):
        hl.save_vehicle(cfg, path)
        assert hl.load_vehicle(path) == cfg
    # Units as for every key, and the errors' key paths.
    hl.save_vehicle(hl.preset("IC-3"), path)
    plain = path.read_text()
    assert plain.count('damper = "fixed"') == 1

    def with_damper(inline: str) -> str:  # a table damper has no use for the fixed orifice's area: refused if given
        return re.sub(r"^orifice_area = .*\n", "", plain, flags=re.M).replace(
            'damper = "fixed"', f'damper = {{ type = "table", {inline} }}')

    path.write_text(with_damper('velocity = ["-1000 mm/s", 0.0, "1 m/s"], force = ["-9 kN", 0, "12000 N"]'))
    assert hl.load_vehicle(path).damper == hl.TableDamper(velocity=(-1.0, 0.0, 1.0), force=(-9e3, 0.0, 12e3))
    for bad, msg in (('velocity = [-1.0, 0.0, 1.0], force = ["-9 kN", "9 kN", "8 kN"]', r"damper\.force\[2\]: expected > "),
                     ('velocity = [-1.0, "2 kN", 1.0], force = [1, 2, 3]', r"damper\.velocity\[1\]: got '2 kN': expected a quantity in m/s"),
                     ('velocity = 3.0, force = [1, 2, 3]', r"damper\.velocity: got 3\.0: expected a list of numbers"),
                     ('velocity = [-1.0, 1.0], force = [1, 2], speed = 2', r"damper\.speed: unknown key")):
        path.write_text(with_damper(bad))
        with pytest.raises(ValueError, match=msg):
            hl.load_vehicle(path)


def test_a_dyno_csv(tmp_path: Path) -> None:
    p = tmp_path / "dyno.csv"
    p.write_text("# a dyno curve\nvelocity [mm/s], force [kN]\n" + "".join(f"{1e3 * v}, {f / 1e3}\n" for v, f in zip(V, F)))
    t = hl.TableDamper.from_csv(p)
    np.testing.assert_allclose(t.velocity, V, rtol=1e-15)
    np.testing.assert_allclose(t.force, F, rtol=1e-15)
    p.write_text("velocity [m/s], force\n-1, -2\n0, 0\n0.5, 1\n")
    assert hl.TableDamper.from_csv(p, units={"force": "N"}).force == (-2.0, 0.0, 1.0)
    p.write_text("velocity [m/s], force [N]\n-1, -2\n0.5, 1\n0.2, 3\n")
    with pytest.raises(ValueError, match=r"dyno\.csv, line 4: column 'velocity': 0\.2 after 0\.5"):
        hl.TableDamper.from_csv(p)
    p.write_text("velocity [m/s], force [m]\n-1, -2\n0.5, 1\n")
    with pytest.raises(ValueError, match=r"column 'force' in 'm' is a length; expected a force"):
        hl.TableDamper.from_csv(p)
    p.write_text("velocity [m/s], force [N]\n0.1, -2\n0.5, 1\n")
    with pytest.raises(ValueError, match=r"dyno\.csv: damper\.velocity\[0\]: expected < 0"):
        hl.TableDamper.from_csv(p)


def test_a_table_run_beyond_its_samples_is_a_damper_range_finding() -> None:
    road = hl.excitation.half_sine(0.02, 0.2, 0.1, wheels="left")
    short = hl.TableDamper(velocity=(-0.05, 0.0, 0.05), force=(-300.0, 0.0, 400.0))
    with pytest.warns(hl.ModelValidityWarning, match="damper_range"):
        res = hl.simulate(hl.preset("IC-3").replace(damper=short), road=road, t_end=1.0, dt=2e-3, outputs="all")
    (f,) = [f for f in res.warnings if f.condition == "damper_range"]
    v = -res.orifice_flow / hl.preset("IC-3").head_area
    assert f.extent == pytest.approx(np.abs(v).max()) and f.extent > 0.05 and f.unit == "m/s"
    assert "measured damper table at left run beyond its samples" in f.message  # the bump is under the left wheel
    wide = hl.simulate(hl.preset("IC-3").replace(damper=hl.TableDamper(velocity=V, force=F)), road=road, t_end=1.0, dt=2e-3)
    assert np.abs(-wide.orifice_flow / hl.preset("IC-3").head_area).max() < 1.0
    assert "damper_range" not in [f.condition for f in wide.warnings]
