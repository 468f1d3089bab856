"""Nothing computed is lost: a `smsdem cut` killed (SIGKILL) at random moments leaves a folder that
loads, and resuming it gives the summary of the run that was never killed."""

import dataclasses
import json
import random
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

import smsdem as sd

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
    with pytest.raises(ValueError, match=r"holds a run of another case \(distance 0\.020000000000000004 there, 0\.021 here\)"):
        dataclasses.replace(case, distance=0.021).check_run_in(tmp_path)


def test_a_folder_resumes_on_another_thread_count_to_the_same_numbers(tmp_path, monkeypatch):
    case = sd.Case(rock="black", scale=0.05, distance=0.002, threads=2, backend="cpu")
    straight = case.run(tmp_path / "straight", progress=False).summary()
    step, calls = sd.Simulation.step, {"n": 0}

    def interrupted_step(self, n=1):
        calls["n"] += 1
        if calls["n"] == 60:  # midway through the cut: Ctrl-C
            raise KeyboardInterrupt
        step(self, n)

    monkeypatch.setattr(sd.Simulation, "step", interrupted_step)
    stopped = case.run(tmp_path / "switched", progress=False, checkpoint_every=0.05)
    assert stopped.run["interrupted"] and 0 < stopped.cut_distance < 0.002
    monkeypatch.setattr(sd.Simulation, "step", step)
    # Gone on with on the default pool (here one thread: the block is small): the same numbers.
    resumed = dataclasses.replace(case, threads=None).run(tmp_path / "switched", progress=False, resume=True)
    assert json.loads((tmp_path / "switched" / "case.json").read_text())["threads"] is None
    assert {k: v for k, v in resumed.summary().items() if k not in TIMINGS} == \
        {k: v for k, v in straight.items() if k not in TIMINGS}


def test_resuming_a_folder_without_a_checkpoint_warns_at_once_and_a_sweep_s_new_cases_do_not(tmp_path):
    import warnings

    case = sd.Case(rock="black", scale=0.05, distance=0.0005, dry=True, backend="cpu")
    with pytest.warns(RuntimeWarning, match=f"^no checkpoint in {tmp_path / 'typo'}: the run starts afresh$"):
        case.run(tmp_path / "typo", progress=False, resume=True)
    with warnings.catch_warnings(record=True) as told:
        warnings.simplefilter("always")
        sd.sweep([case], tmp_path / "sweep", workers=1, progress=False, figures=False)
    assert not [w for w in told if "no checkpoint" in str(w.message)]


def test_a_checkpoint_taken_during_a_cut_carries_the_wall_time_spent_so_far(tmp_path):
    # Flushed every 50 ms: the last checkpoint is from near the cut's end, not its start.
    case = sd.Case(scale=0.1, distance=0.002, pressure=0.0, dry=True)
    begun = time.perf_counter()
    result = case.run(tmp_path / "run", progress=False, checkpoint_every=0.05)
    whole = time.perf_counter() - begun
    with np.load(tmp_path / "run" / "checkpoint.npz") as z:
        carried = json.loads(str(z["meta"]))["case"]["wall_time"]
    # The packing is outside the cut's wall time; the cut itself is most of it.
    assert 0.0 < carried <= result.run["wall_time_s"] < whole
    assert carried > 0.5 * result.run["wall_time_s"]
