"""The folder a case runs into: what it holds (case.json, the checkpoint, a summary), whether a
case may go on with the run there (the same case, or the same cut further), and the writes that
keep a running case's state in it. Case.run, `smsdem cut` and the sweeps ask it."""

from __future__ import annotations

import dataclasses
import json
import warnings
from dataclasses import asdict
from pathlib import Path

#: What a case run into a folder leaves there besides the result: its request and its checkpoint.
CASE_FILE, CHECKPOINT = "case.json", "checkpoint.npz"

#: The case fields that say where a case runs, not what it computes: a run may go on with others.
WHERE_IT_RUNS = ("threads", "backend")


def same_value(a, b) -> bool:
    """Case values equal, floats to the 12 digits a default distance is rounded to (it was saved
    unrounded before)."""
    if isinstance(a, float) and isinstance(b, float):
        return f"{a:.12g}" == f"{b:.12g}"
    return a == b


def finished(folder: Path) -> dict | None:
    """The summary of a case run to its end into `folder`, else None (none run there, or one
    interrupted, whose summary says so, or diverged)."""
    try:
        s = json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    return None if s.get("interrupted", True) or s.get("error") else s


def case_in(out):
    """The case run in `out` (Case.from_folder), None where none was."""
    from .case import Case

    return Case.from_folder(out) if (Path(out) / CASE_FILE).exists() else None


def differences(case, out) -> list[str]:
    """Case.differences: how the case run in `out` differs from `case`."""
    there = case_in(out)
    return [] if there is None else changes(asdict(there), asdict(case))


def extends(case, there) -> bool:
    """Whether `case` is `there` (the case run in a folder, or None) cut further."""
    return there is not None and further_than(case, there.distance) and same_cut(case, there)


def further_than(case, distance: float) -> bool:
    """Whether `case` cuts further than `distance` (m), not equal to it to 12 digits."""
    return case.distance > distance and not same_value(case.distance, float(distance))


def same_cut(case, other) -> bool:
    """Whether two cases compute the same cut but perhaps for its distance."""
    return not changes(asdict(other), asdict(dataclasses.replace(case, distance=other.distance)))


def done_in(case, out) -> bool:
    """Case.done_in: whether `out` holds `case` run to its end."""
    summary = finished(Path(out))
    if summary is None:
        return False
    request = (summary.get("case") or {}).get("request")
    return not further_than(case, request["distance"]) if request else not extends(case, case_in(out))


def check_resume(case, out) -> None:
    """Case.check_run_in: refuse to go on in `out` with another case than the one run there."""
    there = case_in(out)
    changed = [] if there is None else changes(asdict(there), asdict(case))
    if not changed or extends(case, there):
        return
    if same_cut(case, there):
        raise ValueError(f"resume: {out} was run to cut {there.distance:g} m; a run goes on from there to that "
                         f"distance or further, not back to {case.distance:g} m (run the shorter cut into another "
                         "folder)")
    raise ValueError(f"resume: {out} holds a run of another case ({'; '.join(changed)}); go on with it as it was "
                     f"(smsdem cut --resume {out}, or smsdem run with its case file and --resume), cut it further "
                     "(a longer distance), or run this case into another folder")


def changes(before: dict, now: dict, prefix: str = "") -> list[str]:
    """"field X there, Y here" for each field of `now` that differs from `before`'s, an own rock's
    field by field (rock.bond.cohesion ...). Its lab values (macro) are not what a case computes."""
    out = []
    for k, v in now.items():
        was = before.get(k)
        if k == "macro" or prefix == "" and k in WHERE_IT_RUNS:
            continue
        if isinstance(v, dict) and isinstance(was, dict):
            out += changes(was, v, f"{prefix}{k}.")
        elif not same_value(was, v):
            out.append(f"{prefix}{k} {was!r} there, {v!r} here")
    return out


def aim(case, sim, checkpoint: Path, ended: bool) -> None:
    """Aim a resumed cut at `case`'s distance, which is its checkpoint's or longer. Where a
    finished cut goes further from a checkpoint short of its end (a folder saved before the
    end's state was kept), say that the cut it ran is run again."""
    cutting, goal = sim._case, sim._case.goal
    cutting.extend_to(sim, case.distance)
    if ended and cutting.goal > goal > sim.steps:
        warnings.warn(f"resume: {checkpoint} holds the cut at {cutting.distance() * 1e3:.3g} mm, short of the end of "
                      "the cut run there (saved before the end's state was kept): the longer cut goes on from there, "
                      "to the same numbers, in more time", RuntimeWarning, stacklevel=3)


def flush(case, sim, out: Path) -> None:
    """The checkpoint and the records so far, so a run killed from here on loses nothing more."""
    from .result import Result

    try:
        sim.save_checkpoint(out / CHECKPOINT)
        partial = Result.from_simulation(sim, sim._case, interrupted=True, error=None, now=True)
        save(case, partial, out, figures=False)
    except OSError as e:  # a full disk, say: the run goes on, and tries again at the next flush
        warnings.warn(f"could not write the checkpoint and records into {out} ({e.strerror}); the run "
                      f"goes on, its records in memory, and tries again in {sim._case.flush_every:g} s", RuntimeWarning,
                      stacklevel=2)


def keep_end(sim, out: Path) -> None:
    """The checkpoint of the cut at its distance: what a longer cut of this case goes on from."""
    try:
        sim.save_checkpoint(out / CHECKPOINT)
    except OSError as e:  # a full disk: the result's own save then says so
        warnings.warn(f"could not write the end's checkpoint into {out} ({e.strerror}); a longer cut of "
                      "this case goes on from the last one", RuntimeWarning, stacklevel=2)


def save(case, result, out, *, figures: bool = True) -> Path:
    """`result` saved into `out` (io.save), the request it ran for (`case`) in its summary."""
    from .io import save as save_result

    result.case["request"] = asdict(case)
    return save_result(result, out, figures=figures, snapshots=figures)  # into its own folder: its case.json stays
