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


#: the columns every batch row gets (hl.validity.flags)
FLAGS = [f"flag_{c}" for c in hl.validity.CONDITIONS]


def peak_roll(res):  # module level: picklable for Dask
    return {"peak_roll": float(np.abs(res.roll).max()), "steps": res.stats["steps"]}


def test_batch_equals_single_runs_and_keeps_going_after_failures():
    jobs = _jobs(4)
    jobs.insert(3, dict(config=hl.preset("IC-3"), road=hl.excitation.half_sine(0.05, 0.2, 0.0), max_steps=3,
                        method="adams"))
    out = hl.run_batch(jobs, threads=2, progress=False)
    assert isinstance(out[3], hl.JobError) and out[3].kind == "SimulationError" and out[3].flag == "CV_TOO_MUCH_WORK"
    assert not out[3] and out[3].index == 3
    for i, job in enumerate(jobs):
        if isinstance(out[i], hl.Result):
            kw = dict(job)
            with hl.validity.collecting():  # the thesis' bump lifts the wheels: a batch collects, as here
                single = hl.simulate(kw.pop("config"), **kw)
            np.testing.assert_array_equal(out[i].q, single.q)
            assert out[i].warnings == single.warnings
    assert sum(isinstance(r, hl.Result) for r in out) == 4


@pytest.mark.parametrize("bad,message", [
    (dict(t_emd=2.0), r"^jobs\[2\]: unknown key 't_emd'; did you mean 't_end'\? \(known keys: config, road, "),
    (dict(roads=None), r"^jobs\[2\]: unknown key 'roads'; did you mean 'road'\?"),
    (dict(zzz=1), r"^jobs\[2\]: unknown key 'zzz' \(known keys"),
    (dict(dt=-1.0), r"^jobs\[2\]: dt: expected a finite number > 0, got -1.0"),
    (dict(on_error="partial"), r"^jobs\[2\]: on_error"),
    (None, r"^jobs\[2\]: expected a dict"),
    ("no config", r"^jobs\[2\]: expected the key 'config'"),
])
def test_a_bad_job_is_refused_before_any_job_runs(bad, message, monkeypatch):
    from hydrolink import batch

    def no_runs(*a, **k):
        raise AssertionError("a job ran before the batch was checked")

    monkeypatch.setattr(batch._core, "simulate_batch", no_runs)
    jobs = _jobs(4)
    if bad is None:
        jobs[2] = "not a job"
    elif bad == "no config":
        jobs[2] = dict(t_end=1.0)
    else:
        jobs[2] = {**jobs[2], **bad}
    with pytest.raises(ValueError, match=message):
        hl.run_batch(jobs, progress=False)


def test_metrics_may_take_the_job_too():
    jobs = _jobs(3)
    for i, j in enumerate(jobs):
        j["t_end"] = 1.0 + i

    rows = hl.run_batch(jobs, progress=False, metrics=lambda r, job: {"t_end": job["t_end"], "last": float(r.t[-1])})
    assert [(r["t_end"], r["last"]) for r in rows] == [(1.0, 1.0), (2.0, 2.0), (3.0, 3.0)]
    assert hl.run_batch(jobs[:1], progress=False, metrics=peak_roll)[0]["peak_roll"] > 0  # (result) alone
    with pytest.raises(ValueError, match="metrics"):
        hl.run_batch(jobs, progress=False, metrics="peak_roll")


def test_the_progress_bar_only_on_a_terminal_or_when_asked(capsys, monkeypatch):
    import io
    import sys

    jobs = _jobs(2)
    hl.run_batch(jobs)  # stderr is captured here: not a terminal, so no bar
    assert capsys.readouterr().err == ""

    class Terminal(io.StringIO):
        def isatty(self):
            return True

    term = Terminal()
    monkeypatch.setattr(sys, "stderr", term)
    hl.run_batch(jobs)
    assert "runs" in term.getvalue()
    monkeypatch.undo()
    hl.run_batch(jobs, progress=True)
    assert "runs" in capsys.readouterr().err
    with pytest.raises(ValueError, match="progress: expected True, False or None"):
        hl.run_batch(jobs, progress="yes")


def test_the_error_column_only_when_a_job_failed():
    ok = hl.run_batch(_jobs(3), progress=False, metrics=peak_roll)
    assert "error" not in hl.batch.table(ok).columns
    jobs = _jobs(3)
    jobs[1] = dict(jobs[1], max_steps=3)
    rows = hl.run_batch(jobs, progress=False, metrics=peak_roll)
    df = hl.batch.table(rows, columns={"job": [0, 1, 2]})
    assert list(df.columns) == ["job", "peak_roll", "steps", *FLAGS, "error"]
    assert df["error"].tolist()[0] == "" and df["error"].tolist()[1].startswith("SimulationError: ")
    assert np.isnan(df["peak_roll"][1]) and df["peak_roll"][0] > 0


def test_threads_do_not_change_results_and_metrics_make_a_table():
    a = hl.run_batch(_jobs(), threads=1, progress=False, metrics=peak_roll)
    b = hl.run_batch(_jobs(), threads=2, progress=False, metrics=peak_roll)
    assert a == b
    df = hl.batch.table(a, columns={"orifice_area": np.linspace(2e-4, 5e-4, 6)})
    assert list(df.columns) == ["orifice_area", "peak_roll", "steps", *FLAGS]  # no failure: no error column
    # the orifice sweep: the tyre leaves the ground in all but the largest orifice
    assert df["flag_tyre_lift_off"].tolist() == [True] * 5 + [False]
    assert len(df) == 6 and (df["peak_roll"] > 0).all()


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
        planned = hl.distributed.run_batch(jobs, metrics=peak_roll, client=client, progress=False)  # cost-based
        with pytest.raises(ValueError, match="chunk_size: expected an int >= 1 or None, got 0"):
            hl.distributed.run_batch(jobs, metrics=peak_roll, client=client, chunk_size=0)
    assert dist.equals(local) and planned.equals(local)
    assert set(FLAGS) <= set(dist.columns) and dist["flag_tyre_lift_off"].tolist() == [True] * 5 + [False]


def test_chunks_follow_the_cost_of_the_jobs():
    plan = hl.distributed.plan_chunks
    # costly jobs go one per chunk; cheap ones are gathered to about the target
    assert plan([0.9] * 8, 2) == [(i, i + 1) for i in range(8)]
    assert plan([0.1] * 40, 2, target=0.5) == [(i, i + 5) for i in range(0, 40, 5)]
    # at least two chunks per worker, their number a multiple of the workers, so equal jobs
    # end together (the old default cut 10 jobs into 5 chunks of 2: 6 jobs on one worker)
    assert [b - a for a, b in plan([0.005] * 98, 2, target=0.5)] == [24, 25, 24, 25]
    assert [b - a for a, b in plan([0.01] * 10, 2, target=10.0)] == [2, 3, 2, 3]
    assert [b - a for a, b in plan([0.01] * 10, 3, target=10.0)] == [2, 1, 2, 2, 1, 2]
    assert [b - a for a, b in plan([2.0, 0.1, 0.1], 2)] == [1, 2]  # a costly job alone
    # chunks are consecutive and cover every job once
    for costs in ([2.0, 0.1, 0.1], [0.3, 0.01, 0.5, 0.2] * 7, [1e-4] * 3):
        chunks = plan(costs, 3)
        assert chunks[0][0] == 0 and chunks[-1][1] == len(costs)
        assert all(a < b for a, b in chunks) and all(chunks[i][1] == chunks[i + 1][0] for i in range(len(chunks) - 1))
    assert plan([], 2) == []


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


def test_an_explicit_method_for_the_compressible_fidelity_is_refused_before_the_batch_runs():
    jobs = _jobs(2) + [dict(config=hl.preset("IC-3"), t_end=0.1, method="dopri5", fidelity="compressible")]
    with pytest.raises(ValueError, match=r"^jobs\[2\]: method: expected 'bdf', 'rodas5p', 'arkode_dirk' or 'adams' for the compressible"):
        hl.run_batch(jobs, progress=False)


def test_batch_outcomes_report_their_thread_and_cpu_time():
    # What benchmarks/run.py reads a batch's scaling from on a shared machine.
    from hydrolink import _core, batch
    args = [p[1] for p in batch.prepare_jobs(_jobs(6))]
    one = _core.simulate_batch(args, 1)
    two = _core.simulate_batch(args, 2)
    assert {o.worker for o in one} == {0} and {o.worker for o in two} <= {0, 1}
    assert all(o.ok and 0 < o.cpu_time < 10 for o in one + two)
