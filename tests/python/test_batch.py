"""Batches in C++ threads and on Dask."""

import pickle

import numpy as np
import pytest

import hydrolink as hl


def _jobs(n=6):
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    return [dict(config=cfg.replace(orifice_area=a), road=road, t_end=2.0, dt=1e-2)
            for a in np.linspace(2e-4, 5e-4, n)]


def peak_roll(res):  # module level: picklable for Dask
    return {"peak_roll": float(np.abs(res.roll).max()), "steps": res.stats["steps"]}


def test_batch_equals_single_runs_and_keeps_going_after_failures():
    jobs = _jobs(4)
    jobs.insert(1, dict(config=hl.preset("IC-3"), dt=-1.0))  # bad argument
    jobs.insert(3, dict(config=hl.preset("IC-3"), road=hl.excitation.half_sine(0.05, 0.2, 0.0), max_steps=3))
    jobs.append("not a job")
    out = hl.run_batch(jobs, threads=2, progress=False)
    assert isinstance(out[1], hl.JobError) and out[1].kind == "ValueError" and "dt" in out[1].message
    assert isinstance(out[3], hl.JobError) and out[3].kind == "SimulationError" and out[3].flag == "CV_TOO_MUCH_WORK"
    assert isinstance(out[-1], hl.JobError) and not out[-1]
    for i, job in enumerate(jobs):
        if isinstance(out[i], hl.Result):
            kw = dict(job)
            single = hl.simulate(kw.pop("config"), **kw)
            np.testing.assert_array_equal(out[i].q, single.q)


def test_threads_do_not_change_results_and_metrics_make_a_table():
    a = hl.run_batch(_jobs(), threads=1, progress=False, metrics=peak_roll)
    b = hl.run_batch(_jobs(), threads=2, progress=False, metrics=peak_roll)
    assert a == b
    df = hl.batch.table(a, columns={"orifice_area": np.linspace(2e-4, 5e-4, 6)})
    assert list(df.columns) == ["orifice_area", "peak_roll", "steps", "error"]
    assert len(df) == 6 and df["error"].eq("").all() and (df["peak_roll"] > 0).all()


def test_configs_inputs_and_results_pickle():
    cfg = hl.preset("IC-2").replace(damper="multistage", strut_half_track=(0.65, 0.75))
    assert pickle.loads(pickle.dumps(cfg)) == cfg
    road = hl.excitation.half_sine(0.04, 0.2, 0.1, "left") + hl.excitation.harmonic(0.01, 3.0, "both", 0.5)
    road2 = pickle.loads(pickle.dumps(road))
    for t in (0.15, 0.8):
        assert road(t) == road2(t)
    res = hl.simulate(cfg, road=road, t_end=1.0, dt=0.01)
    np.testing.assert_array_equal(pickle.loads(pickle.dumps(res)).q, res.q)


def test_dask_local_cluster_equals_the_local_batch():
    from dask.distributed import Client, LocalCluster

    jobs = _jobs(6)
    local = hl.batch.table(hl.run_batch(jobs, progress=False, metrics=peak_roll))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        dist = hl.distributed.run_batch(jobs, metrics=peak_roll, client=client, chunk_size=2, progress=False)
    assert dist.equals(local)


def test_design_carries_the_load_and_pareto_front(tmp_path, monkeypatch):
    from hydrolink.thesis import optimization as opt

    designs = opt.sample(5, seed=3)
    for x in designs:
        cfg = opt.design_config(x)
        assert hl.static_properties(cfg).load_capacity == pytest.approx(cfg.sprung_mass * cfg.gravity, rel=1e-9)
        assert max(abs(d) for d in hl.static_equilibrium(cfg).deflection) < 1e-9
    rows = [{"feasible": True, "a": 1, "b": 3}, {"feasible": True, "a": 2, "b": 2}, {"feasible": True, "a": 2, "b": 3},
            {"feasible": False, "a": 0, "b": 0}]
    assert opt.pareto(rows, ("a", "b")) == rows[:2]
    cache = tmp_path / "cache.jsonl"
    first = opt.evaluate(designs[:3], cache=cache, duration=4.0, progress=False)
    assert all("weighted_rms_vertical" in r for r in first)

    def no_runs(*a, **k):
        raise AssertionError("a cached design was run again")

    monkeypatch.setattr(opt, "run_batch", no_runs)
    again = opt.evaluate(designs[:3], cache=cache, duration=4.0, progress=False)
    assert [r["weighted_rms_vertical"] for r in again] == [r["weighted_rms_vertical"] for r in first]
