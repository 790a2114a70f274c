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
        # full vehicles travel to the workers as well (pickled vehicle, per-axle delays)
        road = hl.excitation.half_sine(0.02, 0.2, 0.1, "left")
        full_jobs = [dict(config=hl.load_vehicle(name), road=road, speed=12.0, t_end=0.5, dt=1e-2)
                     for name in ("truck", "tri-axle", "offroad-x")]
        full_dist = hl.distributed.run_batch(full_jobs, metrics=peak_roll, client=client, chunk_size=1, progress=False)
        with pytest.raises(ValueError, match="chunk_size: expected an int >= 1 or None, got 0"):
            hl.distributed.run_batch(jobs, metrics=peak_roll, client=client, chunk_size=0)
    assert dist.equals(local) and planned.equals(local)
    assert full_dist.equals(hl.batch.table(hl.run_batch(full_jobs, progress=False, metrics=peak_roll)))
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


# --- streaming, files, resume (issue 29, section 1) --------------------------------------

def _bump_jobs(n, t_end=0.5):
    cfg = hl.preset("IC-3")
    road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
    return [dict(config=cfg.replace(orifice_area=a), road=road, t_end=t_end, dt=1e-2)
            for a in np.linspace(2e-4, 5e-4, n)]


class _CountRuns:
    """simulate_batch, counting the jobs it is given (what a batch really ran)."""

    def __init__(self, monkeypatch):
        from hydrolink import batch

        self.runs = 0
        real = batch._core.simulate_batch

        def counted(args, threads=0, control=None):
            self.runs += len(args)
            return real(args, threads, control)

        monkeypatch.setattr(batch._core, "simulate_batch", counted)


def test_streamed_chunks_give_the_in_memory_batch(tmp_path):
    jobs = _bump_jobs(11)
    jobs[4] = dict(jobs[4], max_steps=3)  # fails while running: a JobError in its place
    whole = hl.run_batch(jobs, progress=False, metrics=peak_roll, chunk_size=100)
    chunked = hl.run_batch(jobs, progress=False, metrics=peak_roll, chunk_size=3)
    streamed = list(hl.batch.stream(iter(jobs), metrics=peak_roll, chunk_size=2))
    assert chunked == whole and streamed == whole
    assert isinstance(whole[4], hl.JobError) and whole[4].index == 4
    results = list(hl.batch.stream(jobs[:5], chunk_size=2))  # full results, streamed too
    for r, m in zip(results, whole):
        assert (isinstance(r, hl.JobError) and isinstance(m, hl.JobError)) or float(np.abs(r.roll).max()) == m["peak_roll"]
    study = hl.run_batch(jobs, progress=False, metrics=peak_roll, chunk_size=4, out=tmp_path / "study.parquet")
    assert (study.ran, study.failed, study.skipped, study.invalid) == (11, 1, 0, ())
    df = study.table()
    assert df["job"].tolist() == list(range(11)) and df["job_key"].is_unique
    expected = hl.batch.table(whole)
    for col in expected.columns:
        if col != "error":
            np.testing.assert_array_equal(df[col].to_numpy(dtype=float), expected[col].to_numpy(dtype=float))
    assert df["error"][4].startswith("SimulationError: ") and (df["error"].drop(4) == "").all()
    # only whole Parquet files in the folder, readable by pandas as one dataset
    import pandas as pd

    files = sorted(p.name for p in (tmp_path / "study.parquet").iterdir())
    assert files and all(f.startswith("part-") and f.endswith(".parquet") for f in files)
    assert len(pd.read_parquet(tmp_path / "study.parquet")) == 11


def test_a_generator_is_read_as_the_chunks_run():
    read = []

    def jobs():
        for k, job in enumerate(_bump_jobs(40)):
            read.append(k)
            yield job

    first = next(iter(hl.batch.stream(jobs(), metrics=peak_roll, chunk_size=4)))
    assert first["peak_roll"] > 0
    assert len(read) <= 3 * 4  # the chunk reduced, the one running and the next being checked


def test_a_rerun_skips_the_designs_on_disk(tmp_path, monkeypatch):
    out = tmp_path / "study"
    jobs = _bump_jobs(10)
    counter = _CountRuns(monkeypatch)
    first = hl.run_batch(jobs[:6], progress=False, metrics=peak_roll, chunk_size=4, out=out)
    assert (first.ran, first.skipped, counter.runs) == (6, 0, 6)
    (out / ".part-killed-00000.parquet.tmp").write_bytes(b"PAR1 half a file")  # a run killed outright
    again = hl.run_batch(jobs, progress=False, metrics=peak_roll, chunk_size=4, out=out)
    assert (again.ran, again.skipped, counter.runs) == (4, 6, 10)  # only the four new designs ran
    assert not list(out.glob(".*"))  # the dead temporary is gone
    done = hl.run_batch(iter(jobs), progress=False, metrics=peak_roll, out=out)
    assert (done.ran, done.skipped, counter.runs) == (0, 10, 10)
    df = hl.batch.read(out)
    assert df["job"].tolist() == list(range(10))
    single = hl.run_batch(jobs, progress=False, metrics=peak_roll)
    assert df["peak_roll"].tolist() == [r["peak_roll"] for r in single]
    # another study in the same folder is refused, naming the jobs that differ
    other = [dict(j, t_end=0.6) for j in jobs[:3]]
    with pytest.raises(ValueError, match=r"(?s)^jobs\[0\]: differs from the job of this index already in the output "
                                         r"folder.*\njobs\[2\]: differs.*\(3 invalid jobs of 3; none ran"):
        hl.run_batch(other, progress=False, metrics=peak_roll, out=out)
    assert counter.runs == 20  # the ten of `single` alone


def test_ctrl_c_keeps_what_finished_and_a_rerun_completes_it(tmp_path, monkeypatch):
    out = tmp_path / "study"
    jobs = _bump_jobs(12)
    calls = []

    def interrupted(res):
        calls.append(1)
        if len(calls) == 7:  # Ctrl-C while the batch reduces job 6
            raise KeyboardInterrupt
        return peak_roll(res)

    with pytest.raises(KeyboardInterrupt):
        hl.run_batch(jobs, progress=False, metrics=interrupted, chunk_size=3, out=out)
    kept = hl.batch.read(out)
    assert 6 <= len(kept) < 12 and 6 not in kept["job"].tolist()  # the finished ones, whole files only
    assert not list(out.glob(".*"))
    counter = _CountRuns(monkeypatch)
    rest = hl.run_batch(jobs, progress=False, metrics=peak_roll, chunk_size=3, out=out)
    assert rest.ran == counter.runs == 12 - len(kept) and rest.skipped == len(kept)
    assert hl.batch.read(out)["job"].tolist() == list(range(12))


def test_every_bad_job_is_named_and_skip_runs_the_others(tmp_path, monkeypatch):
    jobs = _bump_jobs(9)
    jobs[1] = dict(jobs[1], t_end=-1)
    jobs[5] = dict(jobs[5], t_emd=1.0)
    jobs[8] = "not a job"
    counter = _CountRuns(monkeypatch)
    with pytest.raises(hl.batch.InvalidJobs) as e:
        hl.run_batch(jobs, progress=False, metrics=peak_roll)
    assert [i for i, _ in e.value.errors] == [1, 5, 8] and counter.runs == 0
    lines = str(e.value).splitlines()
    assert lines[0] == "jobs[1]: t_end: expected a finite number > 0, got -1"
    assert lines[1].startswith("jobs[5]: unknown key 't_emd'; did you mean 't_end'?")
    assert lines[2] == "jobs[8]: expected a dict of hl.simulate arguments with 'config', got str"
    assert lines[3] == "(3 invalid jobs of 9; none ran: fix them, or run the others with on_error='skip')"
    out = hl.run_batch(jobs, progress=False, metrics=peak_roll, on_error="skip", chunk_size=4)
    assert counter.runs == 6 and [i for i, r in enumerate(out) if isinstance(r, hl.JobError)] == [1, 5, 8]
    assert out[1].kind == "ValueError" and out[1].message.startswith("t_end: ") and out[0]["peak_roll"] > 0
    assert hl.batch.table(out)["error"][5].startswith("ValueError: unknown key 't_emd'")
    study = hl.run_batch(jobs, progress=False, metrics=peak_roll, on_error="skip", out=tmp_path / "s")
    assert study.ran == 6 and [i for i, _ in study.invalid] == [1, 5, 8]
    assert hl.batch.read(tmp_path / "s")["job"].tolist() == [0, 2, 3, 4, 6, 7]  # bad jobs are not written
    # a generator is read once: checked chunk by chunk, every bad job still named
    with pytest.raises(hl.batch.InvalidJobs, match=r"(?s)jobs\[1\]: .*jobs\[5\]: .*jobs\[8\]: .*read once"):
        hl.run_batch(iter(jobs), progress=False, metrics=peak_roll, chunk_size=4)


@pytest.mark.parametrize("kwargs,message", [
    (dict(on_error="ignore"), r"^on_error: expected 'raise' .* or 'skip' \(run the others\), got 'ignore'"),
    (dict(chunk_size=0), r"^chunk_size: expected an integer in \[1, 1000000\] \(jobs per C\+\+ batch\), got 0"),
    (dict(threads=-2), r"^threads: expected None or 0 \(all cores\) or an integer in \[1, 4096\], got -2"),
    (dict(out="study"), r"^out: writes metrics rows; give metrics="),
])
def test_bad_batch_options_are_named(kwargs, message, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ValueError, match=message):
        hl.run_batch(_bump_jobs(2), progress=False, **kwargs)
    (tmp_path / "a_file").write_text("")
    with pytest.raises(ValueError, match=r"^out: '.*a_file' is a file; expected a Parquet dataset folder"):
        hl.run_batch(_bump_jobs(2), progress=False, metrics=peak_roll, out=tmp_path / "a_file")
    with pytest.raises(ValueError, match=r"^jobs: expected an iterable of job dicts"):
        hl.run_batch(_bump_jobs(1)[0], progress=False)


def test_the_bar_shows_runs_per_second_and_the_time_left(capsys):
    hl.run_batch(_bump_jobs(6), progress=True, metrics=peak_roll, chunk_size=2)
    err = capsys.readouterr().err
    assert "run/s" in err and "<" in err  # [elapsed<left, rate]


_MEMORY = """
import resource, sys
import numpy as np
import hydrolink as hl
road = hl.excitation.half_sine(0.05, 0.2, 0.1, "out-of-phase")
designs = hl.batch.Designs(hl.preset("IC-3"), {"orifice_area": np.linspace(2e-4, 5e-4, int(sys.argv[1]))},
                           road=road, t_end=0.5)
for row in hl.batch.stream(designs, metrics=lambda r: {"roll": float(abs(r.roll).max())}):
    pass
print(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def test_memory_does_not_grow_with_the_number_of_jobs():
    # 0.5 s at 1 ms output: ~180 kB of full result a run, so keeping them (the batch before
    # it streamed) grows by ~190 MB a 1000 jobs: ~390 MB from 500 to 2500 (measured).
    import subprocess
    import sys

    peak = {n: float(subprocess.run([sys.executable, "-c", _MEMORY, str(n)], check=True, capture_output=True,
                                    text=True).stdout.split()[-1]) for n in (500, 2500)}
    assert peak[2500] - peak[500] < 60, peak  # MB


def test_designs_build_their_jobs_when_read():
    cfg = hl.preset("IC-3")
    d = hl.batch.Designs(cfg, {"orifice_area": np.array([2e-4, 3e-4]), "strut_half_track": np.array([[0.6, 0.7], [0.7, 0.7]])},
                         t_end=1.0)
    assert len(d) == 2 and d[1]["config"].orifice_area == 3e-4 and d[0]["config"].strut_half_track == (0.6, 0.7)
    assert d[-1]["t_end"] == 1.0 and len(d[0:2]) == 2 and pickle.loads(pickle.dumps(d))[1]["config"] == d[1]["config"]
    with pytest.raises(ValueError, match=r"^columns: 'orifice_aera' is not a Config field; did you mean 'orifice_area'"):
        hl.batch.Designs(cfg, {"orifice_aera": [1.0]})
    with pytest.raises(ValueError, match=r"^columns: expected the same number of values in every column"):
        hl.batch.Designs(cfg, {"orifice_area": [1.0], "gas_volume": [1.0, 2.0]})


def test_dask_streams_one_file_per_partition_and_resumes(tmp_path, monkeypatch):
    from dask.distributed import Client, LocalCluster

    # Every run in the same second, as a quick resume is: its part files must not overwrite
    # the first run's (jobs 0-4 were lost so when the session was named by second and pid).
    monkeypatch.setattr(hl.distributed.time, "strftime", lambda fmt, *t: "20261222T093000")
    out = tmp_path / "study"
    jobs = _bump_jobs(20)
    local = hl.run_batch(jobs, progress=False, metrics=peak_roll)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        first = hl.distributed.run_batch(jobs[:12], metrics=peak_roll, client=client, chunk_size=5, out=out,
                                         progress=False)
        assert (first.ran, first.skipped) == (12, 0) and len(first.worker_peak_mb) >= 1
        assert len(list(out.glob("part-*.parquet"))) == 3  # 12 jobs in partitions of 5: three files
        designs = hl.batch.Designs(jobs[0]["config"], {"orifice_area": [j["config"].orifice_area for j in jobs]},
                                   road=jobs[0]["road"], t_end=0.5, dt=1e-2)  # the same jobs, built on the workers
        rest = hl.distributed.run_batch(designs, metrics=peak_roll, client=client, out=out, progress=False)
        assert (rest.ran, rest.skipped) == (8, 12)
        bad = list(jobs[:4])
        bad[1], bad[3] = dict(bad[1], dt=0.0), dict(bad[3], t_end=-1)
        with pytest.raises(hl.batch.InvalidJobs, match=r"(?s)^jobs\[1\]: dt: .*\njobs\[3\]: t_end: "):
            hl.distributed.run_batch(bad, metrics=peak_roll, client=client, out=tmp_path / "bad", progress=False)
        assert not (tmp_path / "bad").exists() or not list((tmp_path / "bad").glob("*.parquet"))
        skipped = hl.distributed.run_batch(bad, metrics=peak_roll, client=client, progress=False, on_error="skip")
    df = hl.batch.read(out)
    assert df["job"].tolist() == list(range(20))
    assert df["peak_roll"].tolist() == [r["peak_roll"] for r in local]
    assert skipped["error"].tolist()[1].startswith("ValueError: dt: ") and skipped["error"][0] == ""
