"""Nothing computed is lost: a `smsdem cut` killed (SIGKILL) at random moments leaves a folder that
loads, and resuming it gives the summary of the run that was never killed."""

import contextlib
import dataclasses
import json
import os
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

import smsdem as sd
from conftest import require_gpu

CASE = ["--scale", "0.1", "--distance", "8mm", "--pressure", "10MPa"]
# Everything but the timings must agree.
TIMINGS = {"wall_time_s", "stage_times_s", "case"}


def smsdem(*args):
    return [sys.executable, "-m", "smsdem", *args]


def kill_after(cmd, seconds):
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(seconds)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    return proc.returncode


def test_a_killed_cut_resumes_to_the_uninterrupted_numbers(tmp_path):
    straight, killed = tmp_path / "straight", tmp_path / "killed"
    begun = time.perf_counter()
    subprocess.run(smsdem("cut", *CASE, "--out", str(straight)), check=True, capture_output=True)
    whole = time.perf_counter() - begun  # 7-12 s here, start-up and files included
    rng = random.Random()
    first = smsdem("cut", *CASE, "--checkpoint-every", "0.5s", "--out", str(killed))
    again = smsdem("cut", "--resume", str(killed), "--checkpoint-every", "0.5s")
    # The first kill comes during the cut, the second soon after the resumed run has loaded its
    # checkpoint: moments in proportion to the whole run, so a faster machine kills as early.
    for cmd, (early, late) in ((first, (0.3, 0.6)), (again, (0.15, 0.3))):
        moment = rng.uniform(early, late) * whole
        assert kill_after(cmd, moment) == -signal.SIGKILL, f"the run ended before the kill at {moment:.1f} s"
        if (killed / "result.npz").exists():
            partial = sd.Result.load(killed)  # the folder loads after a kill, whenever it came
            # Killed during the cut, it holds the records so far; killed once the cut was saved
            # (drawing the figures), the whole run.
            assert partial.run["interrupted"] or partial.distance[-1] > 0.0079
    subprocess.run(again, check=True, capture_output=True)
    a = json.loads((killed / "summary.json").read_text())
    b = json.loads((straight / "summary.json").read_text())
    assert {k: v for k, v in a.items() if k not in TIMINGS} == {k: v for k, v in b.items() if k not in TIMINGS}
    assert not a["interrupted"] and a["cut_distance_m"] > 0.0079


def test_resuming_a_folder_with_another_case_is_refused_before_any_work(tmp_path):
    ran = sd.Case(scale=0.05, distance=0.0005)
    (tmp_path / "case.json").write_text(json.dumps(dataclasses.asdict(ran)))
    with pytest.raises(ValueError, match=r"^resume: .* holds a run of another case \(pressure 0\.0 there, 20000000\.0 here\)"):
        dataclasses.replace(ran, pressure=20e6).run(tmp_path, resume=True, progress=False)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["case.json"]


def test_a_folder_saved_before_the_cutter_was_part_of_a_case_resumes_with_the_paper_s_cutter(tmp_path):
    case = sd.Case(scale=0.2)
    assert (case.depth, case.tip_angle, case.inclination, case.tool_friction) == (0.003, 60.0, 45.0, 0.5)
    earlier = {k: v for k, v in dataclasses.asdict(case).items() if k not in ("depth", "tip_angle", "inclination", "tool_friction")}
    (tmp_path / "case.json").write_text(json.dumps(earlier))
    case.check_run_in(tmp_path)
    with pytest.raises(ValueError, match=r"holds a run of another case \(depth 0\.003 there, 0\.002 here\)"):
        dataclasses.replace(case, depth=0.002).check_run_in(tmp_path)


def test_a_default_distance_is_saved_rounded_and_a_folder_saved_unrounded_still_resumes(tmp_path):
    case = sd.Case(scale=0.2)
    assert case.distance == 0.02  # 0.1 m times 0.2, to 12 digits
    earlier = dataclasses.asdict(case) | {"distance": 0.1 * 0.2}  # as case.json held it before
    assert earlier["distance"] != 0.02
    (tmp_path / "case.json").write_text(json.dumps(earlier))
    case.check_run_in(tmp_path)
    with pytest.raises(ValueError, match=r"was run to cut 0\.02 m; a run goes on from there to that distance or further, "
                                         r"not back to 0\.019 m"):
        dataclasses.replace(case, distance=0.019).check_run_in(tmp_path)
    with pytest.raises(ValueError, match=r"holds a run of another case \(distance 0\.020000000000000004 there, 0\.021 "
                                         r"here; seed 1 there, 2 here\)"):
        dataclasses.replace(case, distance=0.021, seed=2).check_run_in(tmp_path)


def test_a_finished_cut_resumed_with_a_longer_distance_gives_the_longer_cut_s_numbers(tmp_path):
    from smsdem.cli import main

    short = ["--scale", "0.05", "--distance", "2mm", "--pressure", "10MPa", "--backend", "cpu", "--quiet"]
    straight = sd.Case(scale=0.05, distance=0.004, pressure=10e6, rock="black", backend="cpu").run(tmp_path / "straight",
                                                                                                 progress=False)
    assert main(["cut", *short, "--out", str(tmp_path / "run")]) == 0
    with np.load(tmp_path / "run" / "checkpoint.npz") as z:  # the end's state, not the last flush's
        assert json.loads(str(z["meta"]))["case"]["goal"] == sd.Result.load(tmp_path / "run").run["steps"]
    with pytest.raises(SystemExit, match=r"not back to 0\.001 m"):
        main(["cut", "--resume", str(tmp_path / "run"), "--distance", "1mm"])
    assert main(["cut", "--resume", str(tmp_path / "run"), "--distance", "4mm", "--quiet"]) == 0
    further = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert further["case"]["request"]["distance"] == 0.004
    assert {k: v for k, v in further.items() if k not in TIMINGS} == \
        {k: v for k, v in straight.summary().items() if k not in TIMINGS}
    # From Python: the finished folder's checkpoint goes on from the end of its cut.
    sim = sd.Simulation.load_checkpoint(tmp_path / "run" / "checkpoint.npz")
    more = sim.run(distance=0.001, progress=False)
    assert more.distance[0] < 1e-4 and 0.0049 < more.cut_distance < 0.0051


def interrupted_cut(case, out, monkeypatch):
    """`case` run into `out` and stopped by a Ctrl-C midway through its cut."""
    step, calls = sd.Simulation.step, {"n": 0}

    def interrupted_step(self, n=1):
        calls["n"] += 1
        if calls["n"] == 60:  # midway through the cut: Ctrl-C
            raise KeyboardInterrupt
        step(self, n)

    monkeypatch.setattr(sd.Simulation, "step", interrupted_step)
    stopped = case.run(out, progress=False, checkpoint_every=0.05)
    assert stopped.run["interrupted"] and 0 < stopped.cut_distance < case.distance
    monkeypatch.setattr(sd.Simulation, "step", step)


def test_a_folder_resumes_on_another_thread_count_to_the_same_numbers(tmp_path, monkeypatch):
    case = sd.Case(rock="black", scale=0.05, distance=0.002, threads=2, backend="cpu")
    straight = case.run(tmp_path / "straight", progress=False).summary()
    interrupted_cut(case, tmp_path / "switched", monkeypatch)
    # Gone on with on the default pool (here one thread: the block is small): the same numbers.
    resumed = dataclasses.replace(case, threads=None).run(tmp_path / "switched", progress=False, resume=True)
    assert json.loads((tmp_path / "switched" / "case.json").read_text())["threads"] is None
    assert {k: v for k, v in resumed.summary().items() if k not in TIMINGS} == \
        {k: v for k, v in straight.items() if k not in TIMINGS}


def test_a_folder_resumes_on_the_backend_asked_for(tmp_path, monkeypatch):
    require_gpu()
    case = sd.Case(rock="black", scale=0.05, distance=0.002, backend="cpu")
    interrupted_cut(case, tmp_path / "run", monkeypatch)
    resumed = dataclasses.replace(case, backend="gpu").run(tmp_path / "run", progress=False, resume=True)
    assert resumed.run["backend"].startswith("gpu: "), "the checkpoint's cpu was kept while case.json said gpu"


def test_a_sigterm_stops_a_cut_as_ctrl_c_does_with_its_records_saved(tmp_path):
    out = tmp_path / "run"
    proc = subprocess.Popen(smsdem("cut", *CASE, "--checkpoint-every", "0.2s", "--quiet", "--out", str(out)),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while not (out / "checkpoint.npz").exists() and proc.poll() is None:  # the cut has begun
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)
    said, _ = proc.communicate()
    assert proc.returncode == 130, "stopped and saved, as by Ctrl-C: not killed"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["interrupted"] and summary["steps"] > 0 and "--resume" in said
    assert sd.Result.load(out).run["interrupted"]


def test_two_runs_into_one_folder_at_once_the_second_is_refused(tmp_path):
    from smsdem import io

    io.claim_folder(tmp_path / "run", "out", {"seed": 1})
    # The second looked before the first had claimed the folder (make_room_for_run found it empty).
    with pytest.raises(ValueError, match=r"^out: another run began in .*run at the same time"):
        io.claim_folder(tmp_path / "run", "out", {"seed": 2})
    assert json.loads((tmp_path / "run" / "case.json").read_text()) == {"seed": 1}
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["case.json"], "no temporary file left"
    (tmp_path / "file").write_text("")
    with pytest.raises(ValueError, match=r"^out: cannot write into .*file/run \(Not a directory\)"):
        io.claim_folder(tmp_path / "file" / "run", "out", {})


def test_a_folder_claimed_without_links_is_claimed_once_still(tmp_path, monkeypatch):
    import errno
    import os

    from smsdem import io

    def no_links(src, dst):
        raise OSError(errno.EPERM, "Operation not permitted", str(src), None, str(dst))

    monkeypatch.setattr(os, "link", no_links)  # FAT, some network mounts
    io.claim_folder(tmp_path / "run", "out", {"seed": 1})
    with pytest.raises(ValueError, match=r"^out: another run began in .*run at the same time"):
        io.claim_folder(tmp_path / "run", "out", {"seed": 2})
    assert sorted(p.name for p in (tmp_path / "run").iterdir()) == ["case.json"]


def test_a_run_killed_in_its_packing_begins_again_by_the_same_command_and_no_other(tmp_path):
    case = sd.Case(scale=0.05, distance=0.0005, dry=True)
    out = tmp_path / "run"
    out.mkdir()
    (out / "case.json").write_text(json.dumps(dataclasses.asdict(case)))  # all a SIGKILL in the packing leaves
    with pytest.raises(ValueError, match=r"^out: .* holds an earlier run \(case\.json\)"):
        dataclasses.replace(case, seed=2).run(out, progress=False)
    assert not case.run(out, progress=False).run["interrupted"]


def test_a_result_that_cannot_be_saved_says_its_checkpoint_goes_on(tmp_path, monkeypatch):
    from smsdem import io

    def full_disk(result, out, **kw):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(io, "save", full_disk)
    case = sd.Case(scale=0.05, distance=0.0005, dry=True)
    with pytest.raises(OSError, match=r"No space left on device: the result could not be saved into .*run; its last "
                                      r"checkpoint there is whole: make room and resume the run"):
        case.run(tmp_path / "run", progress=False, checkpoint_every=1e-3)


def test_no_flush_follows_the_last_chunk_whose_end_is_written_at_once(tmp_path, monkeypatch):
    from smsdem import case_folder

    flushed, real_flush = [], case_folder.flush
    monkeypatch.setattr(case_folder, "flush", lambda case, sim, out: flushed.append(sim.steps) or real_flush(case, sim, out))
    result = sd.Case(scale=0.05, distance=0.001, dry=True, threads=1).run(tmp_path / "run", progress=False,
                                                                           checkpoint_every=1e-9)
    # One at the start and one after every chunk but the last: the end's checkpoint is the end's state.
    assert len(flushed) > 2 and flushed[-1] < result.run["steps"]
    assert sd.Simulation.load_checkpoint(tmp_path / "run" / "checkpoint.npz").steps == result.run["steps"]


def test_a_checkpoint_that_cannot_be_written_warns_and_the_run_goes_on(tmp_path, monkeypatch):
    def full_disk(self, path):
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(sd.Simulation, "save_checkpoint", full_disk)
    case = sd.Case(scale=0.05, distance=0.001, dry=True)
    with pytest.warns(RuntimeWarning, match=r"^could not write the checkpoint and records into .* \(No space left on device\); the run goes on"):
        result = case.run(tmp_path / "run", progress=False, checkpoint_every=0.01)
    assert not result.run["interrupted"] and sd.Result.load(tmp_path / "run").cut_distance == result.cut_distance


def test_a_broken_case_file_is_named(tmp_path):
    for broken in ('{"seed": ', "[]", "null"):
        (tmp_path / "case.json").write_text(broken)
        with pytest.raises(ValueError, match=rf"^{tmp_path / 'case.json'}: not a case this smsdem reads \("):
            sd.Case.from_folder(tmp_path)


def test_resuming_a_folder_without_a_checkpoint_warns_at_once_and_a_sweep_s_new_cases_do_not(tmp_path):
    import warnings

    case = sd.Case(rock="black", scale=0.05, distance=0.0005, dry=True, backend="cpu")
    with pytest.warns(RuntimeWarning, match=f"^no checkpoint in {tmp_path / 'typo'}: the run starts afresh$"):
        case.run(tmp_path / "typo", progress=False, resume=True)
    with warnings.catch_warnings(record=True) as told:
        warnings.simplefilter("always")
        sd.sweep([case], tmp_path / "sweep", workers=1, progress=False, figures=False)
    assert not [w for w in told if "no checkpoint" in str(w.message)]


def test_a_checkpoint_taken_during_a_cut_carries_the_wall_time_spent_so_far(tmp_path, monkeypatch):
    def carried(out):
        with np.load(out / "checkpoint.npz") as z:
            return json.loads(str(z["meta"]))["case"]["wall_time"]

    case = sd.Case(scale=0.1, distance=0.002, pressure=0.0, dry=True)
    begun = time.perf_counter()
    result = case.run(tmp_path / "run", progress=False)
    whole = time.perf_counter() - begun
    # The end's checkpoint carries the whole cut's; the packing is outside it.
    assert 0.0 < carried(tmp_path / "run") == result.run["wall_time_s"] < whole
    # Flushed every 50 ms and stopped midway: the last checkpoint's is a part of the time it ran.
    interrupted_cut(case, tmp_path / "stopped", monkeypatch)
    stopped = sd.Result.load(tmp_path / "stopped").run["wall_time_s"]
    assert 0.0 < carried(tmp_path / "stopped") < stopped


def test_a_case_s_own_damping_reaches_the_engine_its_summary_and_its_checkpoint(tmp_path):
    # Undamped, the local damping takes none of the tool's work; at the default 0.1 it takes some.
    case = sd.Case(scale=0.1, distance=0.002, dry=True, damping=0.0, threads=1)
    undamped = case.run(tmp_path / "run", progress=False, checkpoint_every=0.05)
    assert undamped.case["damping"] == 0.0 and undamped.summary()["tool_work_shares"]["damping"] == 0.0
    assert sd.Simulation.load_checkpoint(tmp_path / "run" / "checkpoint.npz")._case.description["damping"] == 0.0
    assert sd.Case.from_folder(tmp_path / "run") == case
    # From the engine's state, whatever the meta says (older ones: nothing, or null).
    with np.load(tmp_path / "run" / "checkpoint.npz") as z:
        arrays = dict(z)
    meta = json.loads(str(arrays["meta"]))
    meta["case"]["damping"] = None
    np.savez(tmp_path / "old.npz", **{**arrays, "meta": np.array(json.dumps(meta))})
    old = sd.Simulation.load_checkpoint(tmp_path / "old.npz")
    assert old._case.description["damping"] == 0.0 == old.damping
    damped = dataclasses.replace(case, damping=None).run(progress=False)
    assert damped.case["damping"] == 0.1 and damped.summary()["tool_work_shares"]["damping"] > 0.05
    assert dataclasses.replace(case, damping=0.1).damping is None, "the default's, as if left out"


def test_a_sigterm_to_a_sweep_stops_its_running_cases_which_save_and_resume(tmp_path):
    spec = tmp_path / "cases.toml"
    spec.write_text('[base]\nscale = 0.2\ndistance = "10mm"\nbackend = "cpu"\n[product]\npressure = ["0MPa", "10MPa"]\n')
    out = tmp_path / "sweep"
    cmd = smsdem("sweep", str(spec), "--out", str(out), "--workers", "2", "--quiet")
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    while len(list(out.glob("*/checkpoint.npz"))) < 2 and proc.poll() is None:  # both cases cutting
        time.sleep(0.05)
    proc.send_signal(signal.SIGTERM)  # to the sweep alone, as `kill PID` sends it
    _, said = proc.communicate()
    assert proc.returncode == 130 and "smsdem sweep: stopped; the same command goes on from" in said
    cases = [f for f in out.iterdir() if (f / "case.json").exists()]
    # Each case stopped and saved its records, where the sweep used to wait for both to finish.
    assert len(cases) == 2 and all(json.loads((f / "summary.json").read_text())["interrupted"] for f in cases)
    subprocess.run(cmd, check=True, capture_output=True)  # goes on where it stopped
    assert not any(json.loads((f / "summary.json").read_text())["interrupted"] for f in cases)


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="Linux's parent-death signal")
def test_a_sweep_killed_outright_stops_its_running_cases_which_save(tmp_path):
    spec = tmp_path / "cases.toml"
    spec.write_text('[base]\nscale = 0.2\ndistance = "20mm"\nbackend = "cpu"\n[product]\npressure = ["0MPa", "10MPa"]\n')
    out = tmp_path / "sweep"
    # Its own session: whatever is left of it is killed at the end, whatever the outcome.
    proc = subprocess.Popen(smsdem("sweep", str(spec), "--out", str(out), "--workers", "2", "--quiet"),  # processes
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    try:
        while len(list(out.glob("*/checkpoint.npz"))) < 2 and proc.poll() is None:  # both cutting (minutes of it)
            time.sleep(0.05)
        assert proc.poll() is None, "the sweep was running"
        proc.kill()  # SIGKILL: the sweep says nothing to its workers
        proc.wait()
        deadline = time.monotonic() + 60.0
        while _any_left(proc.pid) and time.monotonic() < deadline:  # the workers, saving
            time.sleep(0.1)
        assert not _any_left(proc.pid), "the workers ended"
        saved = [json.loads((f.parent / "summary.json").read_text()) for f in out.glob("*/figures")]  # a save's
        # Each worker stopped when its sweep died, saving what it had cut, not the 20 mm.
        assert len(saved) == 2 and all(s["interrupted"] and s["cut_distance_m"] < 0.02 for s in saved)
    finally:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(proc.pid, signal.SIGKILL)


def _any_left(group: int) -> bool:
    """Whether any process of the process group `group` is still running (a zombie, ended but not
    yet reaped by whatever adopted it, is not)."""
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()  # after the command, which may hold spaces
        except (OSError, IndexError):
            continue  # ended meanwhile
        if int(fields[2]) == group and fields[0] != "Z":
            return True
    return False


def test_a_ctrl_c_while_the_end_s_checkpoint_is_written_saves_the_cut_as_stopped_and_it_resumes(tmp_path, monkeypatch):
    from smsdem import case_folder

    case = sd.Case(scale=0.05, distance=0.001, dry=True, threads=1)
    straight = case.run(tmp_path / "straight", progress=False).summary()
    monkeypatch.setattr(case_folder, "keep_end", lambda sim, out: (_ for _ in ()).throw(KeyboardInterrupt))
    stopped = case.run(tmp_path / "run", progress=False)
    assert stopped.run["interrupted"] and json.loads((tmp_path / "run" / "summary.json").read_text())["interrupted"]
    monkeypatch.undo()
    resumed = case.run(tmp_path / "run", progress=False, resume=True).summary()
    assert {k: v for k, v in resumed.items() if k not in TIMINGS} == {k: v for k, v in straight.items() if k not in TIMINGS}
