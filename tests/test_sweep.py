"""Sweeps: on a real dask.distributed LocalCluster the cases give the summaries they give run one
by one; a failing case is retried, recorded as failed and does not stop the others; a sweep run
again skips what finished; a worker killed mid-sweep costs nothing; bad input is not retried;
a folder run for another case is refused."""

import csv
import dataclasses
import json
import os
import re
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

import distributed  # a test extra (pyproject's [test]): missing, this file fails, it does not skip
import numpy as np
import pytest

import smsdem as sd
from smsdem import sweeps
from smsdem.case import Case
from smsdem.io import write_json
from smsdem.sweeps import case_name, expand, local_executor, sweep
from smsdem.trends import AVERAGED


#: Numbers that must agree exactly between a sweep and the same case run alone (same seed, one thread).
SAME = ("mean_force_n_per_m", "mean_peak_force_n_per_m", "cracks_tensile", "cracks_shear", "fragments", "steps")


def small(pressure, **kw):
    return Case(rock="black", pressure=pressure, scale=0.05, distance=0.002, threads=1, backend="cpu", **kw)


@pytest.fixture(scope="module")
def cluster():
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, \
            distributed.Client(c) as client:
        yield client


def test_a_sweep_on_a_dask_cluster_gives_the_one_by_one_summaries(cluster, tmp_path):
    cases = [small(p) for p in (0.0, 10e6, 20e6)]
    result = sweep(cases, tmp_path / "sweep", executor=cluster, progress=False)
    assert [r["status"] for r in result.rows] == ["done"] * 3 and not result.failed
    for case, row in zip(cases, result.rows):
        alone = case.run(tmp_path / "alone" / case_name(case), progress=False).summary()
        assert {k: row[k] for k in SAME} == {k: alone[k] for k in SAME}
    table = result.table.read_text().splitlines()
    assert table[0].startswith("case,status,attempts,error,rock,pressure") and len(table) == 4


def test_a_failing_case_is_retried_recorded_and_stops_nothing_and_a_rerun_skips_the_finished(tmp_path, monkeypatch):
    # Workers that see no GPU: the case asking for "gpu" raises in its worker, the others run.
    monkeypatch.setenv("WGPU_BACKEND", "gl")
    good = [small(0.0), small(10e6)]
    bad = dataclasses.replace(small(20e6), backend="gpu")
    cases = {"good-0": good[0], "bad": bad, "good-10": good[1]}
    first = sweep(cases, tmp_path, workers=2, retries=1, progress=False)
    rows = {r["case"]: r for r in first.rows}
    assert first.failed == ["bad"]
    # Bad input: not retried, since the same case fails the same way.
    assert rows["bad"]["attempts"] == 1 and 'backend: "gpu" was asked for' in rows["bad"]["error"]
    assert json.loads((tmp_path / "bad" / "failed.json").read_text())["attempts"] == 1
    assert rows["good-0"]["status"] == rows["good-10"]["status"] == "done"
    stamp = (tmp_path / "good-0" / "summary.json").stat().st_mtime_ns
    sizes, pool = [], sweeps.local_executor
    monkeypatch.setattr(sweeps, "local_executor", lambda workers=None, threads=None: sizes.append(workers) or pool(workers))
    again = sweep(cases, tmp_path, workers=2, retries=0, progress=False)
    assert sizes == [1], "the rerun's pool is sized on the one case left, which gets all the cores"
    rows = {r["case"]: r for r in again.rows}
    assert rows["good-0"]["attempts"] == rows["good-10"]["attempts"] == 1, "finished cases keep their count, not rerun"
    assert (tmp_path / "good-0" / "summary.json").stat().st_mtime_ns == stamp
    assert rows["bad"]["attempts"] == 1 and again.failed == ["bad"], "the failed case is tried again"
    assert rows["good-10"]["mean_force_n_per_m"] == first.rows[2]["mean_force_n_per_m"]
    # The tables as the README reads them, with pandas.
    import pandas as pd

    table = pd.read_csv(tmp_path / "sweep.csv")
    assert list(table["case"]) == list(again.dataframe()["case"]) == [r["case"] for r in again.rows]
    assert table.set_index("case").loc["good-10", "mean_force_n_per_m"] == pytest.approx(rows["good-10"]["mean_force_n_per_m"])
    history = pd.read_csv(tmp_path / "good-0" / "force_history.csv")
    assert list(history.columns) == ["time_s", "distance_m", "fx_n_per_m", "fy_n_per_m", "engaged", "peak"] and len(history) > 0
    # The folder read back: the finished cases' rows as the sweep gave them, the failed one's as its table holds it.
    loaded = sd.SweepResult.load(tmp_path)
    assert [r["case"] for r in loaded.rows] == ["good-0", "bad", "good-10"] and loaded.failed == ["bad"]
    assert {k: v for k, v in loaded.rows[2].items()} == rows["good-10"]
    assert loaded.rows[1]["status"] == "failed" and 'backend: "gpu" was asked for' in loaded.rows[1]["error"]
    assert loaded.result("good-10").mean_force == rows["good-10"]["mean_force_n_per_m"]
    with pytest.raises(ValueError, match=r"^result: no case 'good-20' in "):
        loaded.result("good-20")
    with pytest.raises(ValueError, match=r"no sweep\.csv here; is it a sweep's folder\?$"):
        sd.SweepResult.load(tmp_path / "good-0")
    (tmp_path / "good-0" / "summary.json").unlink()  # its folder no longer holds its finished run
    assert sd.SweepResult.load(tmp_path).rows[0]["status"] == "unfinished"


def test_a_case_that_fails_by_chance_is_retried_and_one_that_would_fail_again_is_not(tmp_path, monkeypatch):
    calls, real = [], sweeps.run_case

    def run_case(values, folder, attempt, progress=False):
        calls.append((Path(folder).name, attempt))
        if Path(folder).name == "flaky" and attempt == 1:
            raise OSError("No space left on device")
        if Path(folder).name == "bad":
            raise ValueError("depth: too deep")
        return real(values, folder, attempt, progress)

    monkeypatch.setattr(sweeps, "run_case", run_case)
    result = sweep({"flaky": small(0.0), "bad": small(10e6)}, tmp_path, workers=1, retries=2, progress=False, figures=False)
    rows = {r["case"]: r for r in result.rows}
    assert calls == [("flaky", 1), ("flaky", 2), ("bad", 1)]
    assert (rows["flaky"]["status"], rows["flaky"]["attempts"]) == ("done", 2)
    assert (rows["bad"]["status"], rows["bad"]["attempts"], rows["bad"]["error"]) == ("failed", 1, "ValueError: depth: too deep")


def test_each_case_of_a_sweep_in_this_process_shows_its_own_warnings(tmp_path):
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")  # Python's: once per place and text
        sweep([dataclasses.replace(small(p), distance=5e-4) for p in (0.0, 10e6)], tmp_path, workers=1, progress=False,
              figures=False)
    assert sum(str(w.message).startswith("no forces to average") for w in caught) == 2


def test_our_pool_holds_no_more_cases_than_workers_so_that_ctrl_c_starts_none(tmp_path, monkeypatch):
    import concurrent.futures as cf

    outstanding, most = [], []

    class Counting(cf.ThreadPoolExecutor):
        def submit(self, fn, /, *args, **kwargs):
            outstanding.append(super().submit(fn, *args, **kwargs))
            most.append(sum(not f.done() for f in outstanding))
            return outstanding[-1]

    monkeypatch.setattr(sweeps, "local_executor", lambda workers=None, threads=None: Counting(max_workers=workers))
    monkeypatch.setattr(sweeps, "run_case", lambda values, folder, attempt, progress=False: time.sleep(0.05) or {})
    result = sweep([small(p * 1e6) for p in range(5)], tmp_path, workers=2, progress=False, figures=False)
    assert [r["status"] for r in result.rows] == ["done"] * 5
    assert len(most) == 5 and max(most) == 2, most


def test_a_folder_run_for_another_case_is_refused_before_the_sweep_runs_anything(tmp_path, monkeypatch):
    dry = dataclasses.replace(small(0.0), dry=True, backend="auto")
    (row,) = sweep({"a": dry}, tmp_path, workers=1, progress=False, figures=False).rows
    assert (row["backend"], row["run_backend"]) == ("auto", "none"), "the case's backend, and where its fluid ran"
    settings = (tmp_path / "sweep.json").read_text()
    ran = []
    monkeypatch.setattr(sweeps, "run_case", lambda *a, **k: ran.append(a))
    with pytest.raises(ValueError, match=r"^out: folders hold runs of other cases than these: .*/a \(dry True there, "
                                         r"False here\); run into another folder, or remove those$"):
        sweep({"a": small(0.0), "b": small(20e6)}, tmp_path, workers=1, progress=False, along="pressure")
    assert not ran and not (tmp_path / "b").exists() and (tmp_path / "sweep.json").read_text() == settings
    # Where a case runs is no difference: the finished case is taken as it is.
    again = sweep({"a": dataclasses.replace(dry, backend="cpu", threads=2)}, tmp_path, workers=1, progress=False, figures=False)
    assert not ran and again.rows[0]["status"] == "done"
    # A case.json this smsdem cannot read is named.
    (tmp_path / "a" / "case.json").write_text("{")
    with pytest.raises(ValueError, match=r"/a/case\.json: not a case this smsdem reads \("):
        sweep({"a": dry}, tmp_path, workers=1, progress=False)


def test_a_case_named_again_with_a_longer_distance_is_cut_further_to_the_straight_run_s_numbers(tmp_path, monkeypatch):
    short = dataclasses.replace(small(0.0), distance=0.001)
    sweep({"a": short}, tmp_path / "sweep", workers=1, progress=False, figures=False)
    longer = dataclasses.replace(short, distance=0.002)
    monkeypatch.setattr(Case, "specimen", lambda *a, **k: pytest.fail("packed afresh: not gone on from the cut's end"))
    (row,) = sweep({"a": longer}, tmp_path / "sweep", workers=1, progress=False, figures=False).rows
    monkeypatch.undo()
    straight = longer.run(tmp_path / "straight", progress=False).summary()
    assert row["status"] == "done" and row["distance"] == 0.002
    assert {k: row[k] for k in SAME} == {k: straight[k] for k in SAME}
    # Back to the shorter one: the folder's cut has run past it.
    with pytest.raises(ValueError, match=r"^out: folders hold runs of other cases than these: .*/a \(distance 0\.002 "
                                         r"there, 0\.001 here\)"):
        sweep({"a": short}, tmp_path / "sweep", workers=1, progress=False, figures=False)


def test_a_divergence_in_a_worker_process_comes_back_as_itself_not_as_a_dead_worker():
    import concurrent.futures as cf
    import multiprocessing
    import pickle

    from smsdem.errors import DivergenceError

    e = DivergenceError("diverged at step 7", 7, 1e-6, 3)
    e.checkpoint, e.result = Path("run/checkpoint.npz"), object()
    e.add_note("its records could not be saved")
    back = pickle.loads(pickle.dumps(e))
    assert (str(back), back.step, back.time, back.particle, back.checkpoint, back.result, back.__notes__) == \
        ("diverged at step 7", 7, 1e-6, 3, Path("run/checkpoint.npz"), None, ["its records could not be saved"])
    with cf.ProcessPoolExecutor(1, mp_context=multiprocessing.get_context("spawn")) as pool:
        raised = pool.submit(exec, "from smsdem.errors import DivergenceError\nraise DivergenceError('x', 1, 2.0, 3)")
        assert isinstance(raised.exception(timeout=120), DivergenceError) and raised.exception().particle == 3


@pytest.mark.parametrize("name", ["../escape", "a/b", "", ".", ".."])
def test_a_case_is_named_by_one_folder_inside_the_sweep_s(name, tmp_path):
    with pytest.raises(ValueError, match=r"^cases: a case's name is its folder inside the sweep's"):
        sweep({name: small(0.0)}, tmp_path / "out", workers=1, progress=False)
    assert not (tmp_path / "escape").exists()


def test_killing_a_worker_mid_sweep_loses_nothing(cluster, tmp_path):
    cases = [Case(rock="black", pressure=p, scale=0.1, distance=0.004, threads=1, backend="cpu") for p in (0.0, 10e6)]
    pids = cluster.run(os.getpid)
    out = tmp_path / "sweep"
    box = {}
    runner = threading.Thread(target=lambda: box.update(result=sweep(cases, out, executor=cluster, progress=False)))
    runner.start()
    # Once both cases are under way, kill one worker outright: its nanny starts a new one and the
    # scheduler runs its case again (resuming from the case's checkpoint if it had flushed one).
    deadline = time.monotonic() + 60
    while sum((out / case_name(c) / "case.json").exists() for c in cases) < 2 and time.monotonic() < deadline:
        time.sleep(0.1)
    time.sleep(1.0)
    victim = next(iter(pids.values()))
    os.kill(victim, signal.SIGKILL)
    runner.join(timeout=300)
    assert victim not in cluster.run(os.getpid).values(), "the killed worker was replaced"
    result = box["result"]
    assert [r["status"] for r in result.rows] == ["done", "done"]
    for case, row in zip(cases, result.rows):
        alone = case.run(tmp_path / "alone" / case_name(case), progress=False).summary()
        assert {k: row[k] for k in SAME} == {k: alone[k] for k in SAME}


def test_the_local_pool_gives_each_worker_its_share_of_the_cores_as_its_default_pool():
    # A case that names no thread count then takes the share, or one thread when small, and
    # case.json keeps the None it was given (resumable on a machine with another share).
    for workers, threads, share in ((2, None, max(1, os.cpu_count() // 2)), (1, 3, 3)):
        with local_executor(workers, threads) as pool:
            assert pool.submit(os.getenv, "RAYON_NUM_THREADS").result() == str(share)
    with pytest.raises(ValueError, match="threads"):
        local_executor(1, 0)


def test_a_sweep_of_nothing_is_refused(tmp_path):
    with pytest.raises(ValueError, match="^cases: none given"):
        sweep([], tmp_path)
    with pytest.raises(ValueError, match="^cases: expected smsdem.Case objects or mappings"):
        sweep([3], tmp_path)


def test_a_process_pool_that_forks_is_refused_before_any_work(tmp_path, monkeypatch):
    """A worker forked after this process ran the core would wait for ever on the core's
    thread-pool locks: sweep, calibrate and lab_values refuse such a pool before packing a thing."""
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    import smsdem as sd
    from smsdem import calibrate as cal

    monkeypatch.setattr(cal, "Specimen", None)  # packing anything would raise AttributeError
    targets = cal.Targets(ucs_pa=33.73e6, tensile_strength_pa=3.84e6, young_modulus_pa=9.85e9)
    with ProcessPoolExecutor(max_workers=1, mp_context=multiprocessing.get_context("fork")) as pool:
        for call in (lambda: sweep([small(0.0)], tmp_path, executor=pool), lambda: cal.lab_values(sd.BLACK, executor=pool),
                     lambda: cal.calibrate(sd.BLACK, targets, executor=pool, progress=False)):
            with pytest.raises(ValueError, match='^executor: a process pool that forks.*get_context\\("spawn"\\)'):
                call()
    assert not any(tmp_path.iterdir()), "nothing was written"


def test_a_case_s_folder_names_the_cutter_only_where_it_is_not_the_paper_s():
    assert case_name(Case(scale=0.2)) == case_name(Case(scale=0.2, depth="3mm", tip_angle=60)) == \
        "black-0MPa-1mps-scale0.2-20mm-seed1"
    assert case_name(Case(scale=0.3, depth="4.5mm")) == case_name(Case(scale=0.3))  # 0.0045000000000000005 m
    assert case_name(Case(scale=0.2, depth="5mm", tip_angle=50, inclination=40, tool_friction=0.3)) == \
        "black-0MPa-1mps-scale0.2-20mm-seed1-depth5mm-tip50deg-incl40deg-mu0.3"
    assert case_name(Case(scale=0.2, width="60mm", height=0.12 * 0.2)) == case_name(Case(scale=0.2))
    # Kept as None, the default: the same packing as a case that leaves it out ("84mm" is not 0.12 * 0.7).
    assert Case(scale=0.7, height="84mm").height is None and Case(scale=0.7, height="84mm").block == Case(scale=0.7).block
    assert case_name(Case(scale=0.2, width="80mm", height="48mm")) == "black-0MPa-1mps-scale0.2-20mm-seed1-w80mm-h48mm"
    # The paper's permeability given is the default: one folder, not a second run of the same case.
    assert Case(scale=0.2, permeability="1e-15m^2").permeability is None
    assert case_name(Case(scale=0.2, permeability="1mD")) == "black-0MPa-1mps-scale0.2-20mm-seed1-k9.86923e-16"
    assert case_name(Case(scale=0.2, damping=0.05)) == "black-0MPa-1mps-scale0.2-20mm-seed1-damp0.05"
    assert case_name(Case(scale=0.2, damping=0.1)) == case_name(Case(scale=0.2)), "the default damping"


def test_a_sweep_file_expands_to_its_product_and_explicit_cases():
    spec = {"base": {"scale": 0.05, "distance": "2mm"}, "product": {"rock": ["black", "white"], "pressure": ["0MPa", "10MPa"]},
            "case": [{"rock": "black", "pressure": "30MPa", "seed": 2}]}
    cases = expand(spec)
    assert len(cases) == 5
    assert "white-10MPa-1mps-scale0.05-2mm-seed1" in cases and "black-30MPa-1mps-scale0.05-2mm-seed2" in cases
    with pytest.raises(ValueError, match="product.pressure: a non-empty list"):
        expand({"product": {"pressure": "10MPa"}})
    with pytest.raises(ValueError, match="unknown keys bases"):
        expand({"bases": {}})
    with pytest.raises(ValueError, match="share the folder"):
        expand({"case": [{"rock": "black"}, {"rock": "black"}]})
    # A permeability of its own names the folder too.
    drained = expand({"base": {"scale": 0.05, "distance": "2mm"}, "product": {"permeability": [1e-14, "1mD"]}})
    assert set(drained) == {"black-0MPa-1mps-scale0.05-2mm-seed1-k1e-14", "black-0MPa-1mps-scale0.05-2mm-seed1-k9.86923e-16"}
    # A bad case names itself: which product combination, or which [[case]].
    with pytest.raises(ValueError, match=r"^depth: .* \(in the product's depth = '9mm', pressure = '0MPa'\)$"):
        expand({"base": {"scale": 0.05}, "product": {"depth": ["1mm", "9mm"], "pressure": ["0MPa"]}})
    with pytest.raises(ValueError, match=r"^speed: must be > 0 \(m/s\), got -1\.0 \(in \[\[case\]\] number 2\)$"):
        expand({"base": {"scale": 0.05}, "case": [{"speed": 1}, {"speed": -1}]})


def test_the_sweep_command_runs_a_sweep_file_and_goes_on_from_where_it_stopped(tmp_path, capsys):
    from smsdem.cli import main

    spec = tmp_path / "cases.toml"
    spec.write_text('[base]\nscale = 0.05\ndistance = "2mm"\nbackend = "cpu"\n[product]\npressure = ["0MPa", "10MPa"]\n')
    out = tmp_path / "out"
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 0
    assert f"2 of 2 cases done; wrote {out / 'sweep.csv'} and the trends against the pressure in {out / 'figures'}/" \
        in capsys.readouterr().out
    figures = ["crack_ratio_vs_pressure.png", "force_vs_pressure.png", "specific_energy_vs_pressure.png",
               "work_shares_vs_pressure.png"]
    assert sorted(p.name for p in (out / "figures").iterdir()) == figures
    # Drawn again from the case folders; along a field the cases do not vary, left as they are.
    for p in (out / "figures").iterdir():
        p.unlink()
    assert main(["redraw", str(out)]) == 0 and sorted(p.name for p in (out / "figures").iterdir()) == figures
    capsys.readouterr()
    assert main(["redraw", str(out), "--along", "speed"]) == 3, "asked for, nothing drawn"
    assert "smsdem: along: the finished cases do not vary speed: no trend figures drawn" in capsys.readouterr().err
    assert sorted(p.name for p in (out / "figures").iterdir()) == figures
    stamps = sorted(p.stat().st_mtime_ns for p in out.glob("*/summary.json"))
    assert main(["sweep", str(spec), "--out", str(out), "--workers", "1"]) == 0
    lines = (out / "sweep.csv").read_text().splitlines()
    assert len(lines) == 3 and all(",done,1," in line for line in lines[1:]), "each finished at its first attempt"
    assert sorted(p.stat().st_mtime_ns for p in out.glob("*/summary.json")) == stamps, "the second run skips both"
    spec.write_text("[product]\npressure = 10\n")
    with pytest.raises(SystemExit, match="product.pressure: a non-empty list"):
        main(["sweep", str(spec)])


def test_a_case_too_short_to_engage_says_so_in_the_table(tmp_path):
    with pytest.warns(RuntimeWarning, match="no forces to average"):
        result = sweep([dataclasses.replace(small(0), distance=1e-4)], tmp_path, workers=1, progress=False)  # m
    row = result.rows[0]
    assert row["status"] == "done" and row["mean_force_n_per_m"] is None
    assert row["warnings"].startswith("no forces to average: the cut engages")
    assert "no forces to average" in result.table.read_text()
    # The warning's text has commas; the file's cell has semicolons, so numpy's reader, which
    # knows no quoting, reads the table as pandas does.
    assert "," in row["warnings"]
    table = np.genfromtxt(result.table, delimiter=",", names=True, dtype=None, encoding="utf-8", ndmin=1)
    assert table["warnings"][0] == row["warnings"].replace(",", ";") and table["status"][0] == "done"


def test_a_calibration_on_the_cluster_gives_the_trials_it_gives_here(cluster):
    import smsdem as sd
    from smsdem.calibrate import Targets, calibrate

    targets = Targets(ucs_pa=33.73e6, tensile_strength_pa=3.84e6, young_modulus_pa=9.85e9)
    kw = dict(trials=2, width=0.0125, height=0.025, diameter=0.0125, seed=1, progress=False)
    here = calibrate(sd.PAPER_BLACK, targets, **kw)
    there = calibrate(sd.PAPER_BLACK, targets, executor=cluster, **kw)
    assert there.trials == here.trials


def test_a_sweep_asked_along_a_field_it_cannot_draw_is_refused_before_any_case_runs(tmp_path):
    assert len(expand({"along": "depth", "product": {"depth": ["1mm", "2mm"]}})) == 2
    with pytest.raises(ValueError, match="^along: one of pressure, depth"):
        sweep([small(0.0)], tmp_path, along="rake", progress=False)
    assert not (tmp_path / case_name(small(0.0))).exists()


def test_redraw_draws_the_sweep_s_own_cases_along_what_it_was_asked_and_waits_for_a_finished_one(tmp_path, monkeypatch):
    # Two depths at two pressures, asked along the depth; a stray case folder from another sweep.
    cases = {f"{p:g}-{d}": small(p, depth=d) for p in (0.0, 10e6) for d in ("1mm", "2mm")}
    summaries = {name: {"interrupted": False, "case": {}, **{k: 1.0 for k in AVERAGED}} for name in cases}
    monkeypatch.setattr(sweeps, "run_case", lambda values, folder, attempt, progress=False: summaries[Path(folder).name])
    sweep(cases, tmp_path, workers=1, along="depth", progress=False)
    for name, case in cases.items():  # as Case.run leaves a finished folder
        (tmp_path / name).mkdir(exist_ok=True)
        write_json(tmp_path / name / "case.json", dataclasses.asdict(case))
        write_json(tmp_path / name / "summary.json", summaries[name])
    stray = tmp_path / "stray"
    stray.mkdir()
    write_json(stray / "case.json", dataclasses.asdict(small(0.0, speed=3.0)))
    write_json(stray / "summary.json", summaries["0-1mm"])
    assert [p.name for p in sweeps.redraw(tmp_path)][1] == "force_vs_depth.png"  # as asked, the stray left out
    assert [p.name for p in sweeps.redraw(tmp_path, along="pressure")][1] == "force_vs_pressure.png"
    for name in cases:
        (tmp_path / name / "summary.json").unlink()
    with pytest.raises(ValueError, match="no finished case yet"):
        sweeps.redraw(tmp_path)
    assert sorted(p.name for p in (tmp_path / "figures").iterdir())[1] == "force_vs_pressure.png", "left as they were"


def test_a_script_that_sweeps_without_the_main_guard_is_told_why_its_workers_die(tmp_path):
    script = tmp_path / "noguard.py"
    script.write_text("import smsdem as sd\n"
                      f"sd.sweep([sd.Case(scale=0.05, distance='1mm', dry=True)], {str(tmp_path / 'out')!r}, workers=2, retries=0)\n")
    run = subprocess.run([sys.executable, str(script)], capture_output=True, text=True, timeout=300)
    assert "RuntimeError: smsdem.sweeps.sweep was called while a worker process was starting" in run.stderr
    with open(tmp_path / "out" / "sweep.csv", newline="") as f:
        (row,) = csv.DictReader(f)
    assert row["status"] == "failed" and 'outside `if __name__ == "__main__":`' in row["error"]


def _ignores_sigint(pid: int) -> bool:
    """Whether process `pid` ignores SIGINT (Linux's SigIgn mask, bit 2 for signal 2)."""
    status = Path(f"/proc/{pid}/status").read_text()
    return bool(int(re.search(r"^SigIgn:\s*([0-9a-f]+)$", status, re.M).group(1), 16) & (1 << (signal.SIGINT - 1)))


def test_a_ctrl_c_between_cases_leaves_an_idle_worker_waiting_and_quiet(capfd):
    # A Ctrl-C reaches every process of the terminal's group: an idle worker raised it in the
    # pool's queue, printed multiprocessing's traceback and died, breaking the pool.
    with local_executor(1) as pool:
        first = pool.submit(os.getpid).result(timeout=120)  # that worker exits (a fresh one per case)
        deadline = time.monotonic() + 60
        while not [p for p in pool._processes.values() if p.pid != first] and time.monotonic() < deadline:
            time.sleep(0.1)
        idle = [p.pid for p in pool._processes.values() if p.pid != first]
        assert idle, "no worker waiting for the next case"
        while not _ignores_sigint(idle[0]) and time.monotonic() < deadline:  # past its start-up, waiting
            time.sleep(0.05)
        os.kill(idle[0], signal.SIGINT)
        time.sleep(1)
        assert pool.submit(os.getpid).result(timeout=120) == idle[0]
    assert "KeyboardInterrupt" not in capfd.readouterr().err


def _pid_then_sleep(path: str) -> None:
    Path(path).write_text(str(os.getpid()))
    time.sleep(60)


def test_a_ctrl_c_stops_a_worker_s_running_task(tmp_path):
    # Its case saves its records and stops, as a run at the terminal does.
    with local_executor(1) as pool:
        task = pool.submit(_pid_then_sleep, str(tmp_path / "pid"))
        deadline = time.monotonic() + 60
        while not (tmp_path / "pid").exists() and time.monotonic() < deadline:
            time.sleep(0.05)
        os.kill(int((tmp_path / "pid").read_text()), signal.SIGINT)
        assert isinstance(task.exception(timeout=30), KeyboardInterrupt)
