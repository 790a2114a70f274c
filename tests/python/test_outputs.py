"""outputs=: a run records its states; the derived arrays are computed on first access
(the default) or recorded during the run, with the same values bit for bit (hl.outputs)."""

import pickle
import warnings

import numpy as np
import pytest

import hydrolink as hl

# The runs here compare results or exercise tools; their findings are test_validity's.
pytestmark = pytest.mark.usefixtures("collect_findings")

ROAD = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
LANE = hl.excitation.lane_change(0.3 * 9.81, 0.3, 1.0)


def _same(a, b, names):
    for n in names:
        x, y = getattr(a, n), getattr(b, n)
        assert x.dtype == y.dtype and x.shape == y.shape, n
        np.testing.assert_array_equal(x, y, err_msg=n)


def _runs():
    cfg = hl.preset("IC-3")
    bus = hl.FullVehicle.from_roll_plane(cfg)
    yield "roll plane adams", lambda **kw: hl.simulate(cfg, road=ROAD, lateral=LANE, t_end=1.0, **kw)
    yield "roll plane dopri5", lambda **kw: hl.simulate(cfg, road=ROAD, t_end=1.0, method="dopri5", **kw)
    yield "roll plane compressible", lambda **kw: hl.simulate(cfg, road=ROAD, lateral=LANE, t_end=0.5,
                                                              fidelity="compressible", **kw)
    yield "full vehicle", lambda **kw: hl.simulate(bus, road=ROAD, lateral=LANE, speed=10.0, t_end=0.5, **kw)
    yield "full vehicle compressible", lambda **kw: hl.simulate(bus, road=ROAD, lateral=LANE, speed=10.0,
                                                                     t_end=0.3, fidelity="compressible", **kw)


@pytest.mark.parametrize("name, run", list(_runs()), ids=[n for n, _ in _runs()])
def test_states_only_then_derived_on_access_equals_the_recorded_run(name, run):
    full = run(outputs="all")
    lazy = run()  # the default: the states only
    some = run(outputs=["p2", "tyre_force"])
    n = len(full.t)
    # Without outputs no sample costs a right-hand-side evaluation but the first (kept only
    # where the model can be evaluated, as with outputs); the stepper's are the same.
    assert lazy.stats["rhs_evals"] - 1 == full.stats["rhs_evals"] - n == some.stats["rhs_evals"] - n
    assert "p2" not in vars(lazy) and "p2" in vars(some) and "qdd" not in vars(some)
    _same(full, lazy, hl.outputs.STATES[:3])
    _same(full, lazy, type(full)._ARRAYS)  # the first access derives every missing array
    _same(full, some, type(full)._ARRAYS)
    assert not lazy.p1.flags.writeable


def test_a_states_only_result_pickles_with_every_array_and_batches_take_outputs():
    cfg = hl.preset("IC-2")
    res = hl.simulate(cfg, road=ROAD, t_end=0.5, outputs="states")
    back = pickle.loads(pickle.dumps(res))
    _same(hl.simulate(cfg, road=ROAD, t_end=0.5, outputs="all"), back, hl.Result._ARRAYS)
    jobs = [dict(config=cfg.replace(orifice_area=a), road=ROAD, t_end=0.5, outputs="states") for a in (2e-4, 4e-4)]
    for job, r in zip(jobs, hl.run_batch(jobs, threads=2, progress=False)):
        ref = hl.simulate(**{("vehicle" if k == "config" else k): v for k, v in job.items()})
        assert "strut_force" not in vars(r)
        _same(hl.simulate(job["config"], **{k: v for k, v in job.items() if k not in ("config", "outputs")}, outputs="all"), r, hl.Result._ARRAYS)
        assert ref.stats["rhs_evals"] == r.stats["rhs_evals"]


def test_a_partial_run_derives_its_prefix():
    cfg = hl.preset("IC-3")
    kw = dict(road=ROAD, t=np.r_[np.linspace(0.0, 0.1, 11), 1.0], max_steps=40, on_error="partial")
    full, lazy = hl.simulate(cfg, outputs="all", **kw), hl.simulate(cfg, **kw)
    assert not lazy.complete and 0 < len(lazy.t) < 12
    _same(full, lazy, hl.Result._ARRAYS)


@pytest.mark.parametrize("bad", ["none", ["p2", "pressure"], 3, [1]])
def test_bad_outputs_name_the_argument(bad):
    with pytest.raises(ValueError, match="outputs"):
        hl.simulate(hl.preset("IC-3"), t_end=0.1, outputs=bad)
    with pytest.raises(ValueError, match="outputs"):
        hl.simulate(hl.FullVehicle.from_roll_plane(hl.preset("IC-3")), t_end=0.1, outputs=bad)


# -- the findings of a lazy run -----------------------------------------------------------------

HARSH = hl.excitation.half_sine(0.3, 0.2, 0.1, "left")  # IC-3 reaches an end stop (a derived array's finding)


def _emitted(fn):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        out = fn()
    return out, [w for w in caught if issubclass(w.category, hl.ModelValidityWarning)]


@pytest.mark.parametrize("access", ["p1", "warnings", "derive"])
def test_a_lazy_run_emits_its_findings_once_when_they_are_found_at_the_users_line(access):
    with _outside():
        res, at_call = _emitted(lambda: hl.simulate(hl.preset("IC-3"), road=HARSH, t_end=1.0))
        assert at_call == [] and "p1" not in vars(res)  # nothing derived, nothing found yet
        touch = {"p1": lambda: res.p1, "warnings": lambda: res.warnings, "derive": res.derive}[access]
        _, first = _emitted(touch)
        _, again = _emitted(lambda: (res.p1, res.warnings, res.derive()))
    assert len(first) == 1 and again == []
    assert "end_stop" in str(first[0].message) and first[0].filename == __file__
    assert "end_stop" in {f.condition for f in res.warnings}


def test_an_eager_run_emits_at_the_call_and_a_collected_run_never():
    with _outside():
        _, at_call = _emitted(lambda: hl.simulate(hl.preset("IC-3"), road=HARSH, t_end=1.0, outputs="all"))
        assert len(at_call) == 1 and at_call[0].filename == __file__
        with hl.validity.collecting():
            res = hl.simulate(hl.preset("IC-3"), road=HARSH, t_end=1.0)
        _, later = _emitted(lambda: res.p1)  # read outside collecting(): the run was made inside
        assert later == [] and res.warnings


class _outside:
    """Leaves the module's collecting() for the block (these tests are about the warning)."""

    def __enter__(self):
        import hydrolink.validity as v

        self._token = v._COLLECTING.set(False)

    def __exit__(self, *exc):
        import hydrolink.validity as v

        v._COLLECTING.reset(self._token)
