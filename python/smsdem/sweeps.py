"""Parameter sweeps: many cutting cases, each in its own process and its own folder, on any
`concurrent.futures.Executor`: a local pool of spawned processes by default, or a Dask cluster
(`dask.distributed.Client`, or its executor) for several machines.

A sweep can always be run again: a case whose folder holds it run to its end is skipped
(Case.done_in), one named again with a longer distance is cut further from its end, an
interrupted one resumes from its checkpoint (`Case.run(resume=True)`), and a case that fails is
retried (unless its input was bad or it diverged: that would recur), then recorded as failed with
its error while the others go on. A folder holding a run of another case than the one of its name
is refused before anything runs. The table of all cases
(`sweep.csv`: one row per case, its parameters, status and summary numbers) is written whenever a
case ends, so an interrupted sweep leaves the table of what it finished.
"""

from __future__ import annotations

import concurrent.futures as cf
import contextlib
import itertools
import json
import multiprocessing
import os
import re
import signal
import sys
import traceback
import warnings
from dataclasses import asdict
from pathlib import Path

from . import _validate as check
from .case import Case, beside
from .case_folder import CASE_FILE, finished, same_value
from .errors import DivergenceError, Terminated, show_warning, stop_as_ctrl_c
from .io import write_json
from .sweep_rows import FIGURES, TABLE, SweepResult, attempts_in, row, write_table

FAILURE = "failed.json"
#: How the sweep's figures were asked for (its `along`), so that `redraw` draws them as they were.
SETTINGS = "sweep.json"


def case_name(case: Case) -> str:
    """The folder name of a case: its parameters, e.g. black-20MPa-1mps-scale0.2-20mm-seed1, with
    -w400mm and -h240mm (the block's width and height), -depth5mm, -tip50deg, -incl40deg, -mu0.3
    (the tool's friction), -damp0.05 (the local damping) and -k1e-13 (a permeability, m^2) where
    the case has its own, -cracks-drained with crack drainage, and -dry without pore fluid."""
    rock = re.sub(r"[^A-Za-z0-9._-]+", "-", case.rock_name).strip("-.") or "rock"  # an own rock's name may hold anything
    name = (f"{rock}-{case.pressure / 1e6:g}MPa-{case.speed:g}mps-scale{case.scale:g}-"
            f"{case.distance * 1e3:g}mm-seed{case.seed}")
    default = Case.__dataclass_fields__
    for key, tag in (("width", "w"), ("height", "h")):
        if getattr(case, key) is not None:  # a Case keeps one equal to the scale's as None
            name += f"-{tag}{getattr(case, key) * 1e3:g}mm"
    if not same_value(case.depth, case.paper_depth):  # "4.5mm" is 0.0045000000000000005 m
        name += f"-depth{case.depth * 1e3:g}mm"
    for key, tag, unit in (("tip_angle", "tip", "deg"), ("inclination", "incl", "deg"), ("tool_friction", "mu", "")):
        if not same_value(getattr(case, key), default[key].default):
            name += f"-{tag}{getattr(case, key):g}{unit}"
    if case.damping is not None:
        name += f"-damp{case.damping:g}"
    if case.permeability is not None:
        name += f"-k{case.permeability:g}"
    if case.crack_drainage:
        name += "-cracks-drained"
    return name + ("-dry" if case.dry else "")


def expand(spec: dict, folder=None) -> dict[str, Case]:
    """The cases of a sweep file's contents: `base` (fields every case shares), `product` (lists
    of values, every combination a case) and `case` (a list of explicit cases), each case the base
    updated with its own values; a rock file they name is found in `folder` (the sweep file's),
    as a case file's beside it."""
    unknown = sorted(set(spec) - {"base", "product", "case", "out", "along"})
    if unknown:
        raise ValueError(f"sweep file: unknown keys {', '.join(unknown)} (known: base, product, case, out, along)")
    base = dict(spec.get("base", {}))
    product = spec.get("product", {})
    for key, values in product.items():
        if not isinstance(values, list) or not values:
            raise ValueError(f"product.{key}: a non-empty list of values, got {values!r}")
    combos = [dict(zip(product, values)) for values in itertools.product(*product.values())] if product else []
    explicit = spec.get("case", [])
    if not isinstance(explicit, list):
        raise ValueError("case: a list of tables ([[case]] in TOML)")
    cases = []
    for k, values in enumerate(combos + explicit):
        try:
            given = {**base, **values}
            cases.append(Case.from_mapping(given if folder is None else beside(given, Path(folder))))
        except ValueError as e:
            # The case's own message, and which of the file's cases it is.
            which = (f"the product's {', '.join(f'{key} = {v!r}' for key, v in values.items())}" if k < len(combos)
                     else f"[[case]] number {k - len(combos) + 1}")
            raise ValueError(f"{e} (in {which})") from None
    if not cases:
        raise ValueError("sweep file: no cases (give product lists or [[case]] tables)")
    return named(cases)


def named(cases) -> dict[str, Case]:
    """`cases` (Case objects or mappings of Case fields, or a mapping of folder names to either)
    keyed by folder name."""
    if isinstance(cases, dict):
        items = [(name, _as_case(c)) for name, c in cases.items()]
    else:
        items = [(case_name(c), c) for c in map(_as_case, cases)]
    out = {}
    for name, case in items:
        if name in out:
            raise ValueError(f"cases: two cases share the folder {name!r}")
        if name in (FIGURES, TABLE, SETTINGS):
            raise ValueError(f"cases: {name!r} is the sweep's own; name the case's folder otherwise")
        if not isinstance(name, str) or name in ("", ".", "..") or "/" in name or "\\" in name:
            raise ValueError(f"cases: a case's name is its folder inside the sweep's, one name without / or \\, "
                             f"not . or ..; got {name!r}")
        out[name] = case
    return out


def _as_case(case) -> Case:
    if isinstance(case, Case):
        return case
    if isinstance(case, dict):
        return Case.from_mapping(case)
    raise ValueError(f"cases: expected smsdem.Case objects or mappings of their fields, got {type(case).__name__}")


class CaseInterrupted(RuntimeError):
    """A case stopped by Ctrl-C (its state saved): the sweep stops too."""


def run_case(values: dict, folder: str, attempt: int, progress: bool = False) -> dict:
    """One case in a worker: run (or resume) it into `folder` and return its summary. `attempt`
    only makes each try a distinct task (Dask deduplicates identical calls). A folder that is
    holding a case's run is gone on with (a case interrupted or retried); one without is a new case."""
    resume = (Path(folder) / CASE_FILE).exists()
    # A fresh warnings registry for each case: run one after another in one process, the second
    # case's warnings that read as the first's were shown for the first alone.
    with warnings.catch_warnings():
        result = Case.from_mapping(values).run(folder, progress=progress, resume=resume)
    if result.run["interrupted"]:
        raise CaseInterrupted(f"the run into {folder} was interrupted; run the sweep again to go on")
    return result.summary()


class InProcess(cf.Executor):
    """Runs each case at once in this process (one worker: progress bars, Ctrl-C as in a single
    run)."""

    def submit(self, fn, /, *args, **kwargs):
        future = cf.Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as e:
            future.set_exception(e)
        return future


def trend_figures(rows, out_dir, along: str | None = None) -> list[Path]:
    """The trend figures (the paper's Figs. 14, 16 and 19: the crack ratio, the forces and the
    specific energy; and where the tool's work went) of a sweep's finished cases against `along` or what they vary
    (trends.along_what_varies) into `out_dir`; none when they do not vary it, or nothing but the
    seed. Those an earlier run of the sweep drew there against another axis are removed, but for
    an `along` the cases do not vary, which leaves them as they are and warns. Returns the paths
    written."""
    from . import trends

    axis, means = trends.along_what_varies(rows, along)
    if axis is None and along is not None:
        warnings.warn(f"along: the finished cases do not vary {along}: no trend figures drawn", RuntimeWarning, stacklevel=2)
        return []
    trends.remove(out_dir, [a for a in trends.SWEEP_AXES.values() if a != axis])
    return [] if axis is None else trends.draw(means, out_dir, axis)


def redraw(out, along: str | None = None) -> list[Path]:
    """The trend figures of the sweep run into `out` drawn again (`trend_figures`) from the case
    folders its sweep.csv names, their case.json and finished summaries (SweepResult.load):
    against `along`, by default the field the sweep was asked along (sweep.json), if any. A sweep
    with no finished case yet is refused, its figures left as they are."""
    out = Path(out)
    rows = [r for r in SweepResult.load(out).rows if r["status"] == "done"]
    if along is None and (out / SETTINGS).exists():
        along = json.loads((out / SETTINGS).read_text()).get("along")
    if not rows:
        raise ValueError(f"{out}: no finished case yet; nothing to draw")
    return trend_figures(rows, out / FIGURES, along)


def local_executor(workers: int | None = None, threads: int | None = None) -> cf.Executor:
    """A pool of `workers` spawned processes (default the core count), a fresh process per case:
    never fork a process that has started rayon or wgpu threads. `threads` is each process's
    default pool (its RAYON_NUM_THREADS), default the cores shared out, at least 1: a case that
    names no thread count takes it, or one thread if it is small (where one is faster)."""
    _check_not_starting_a_worker("local_executor")
    workers = check.whole("workers", workers) if workers is not None else os.cpu_count() or 1
    threads = check.whole("threads", threads) if threads is not None else max(1, (os.cpu_count() or 1) // workers)
    return _Workers(max_workers=workers, mp_context=multiprocessing.get_context("spawn"), max_tasks_per_child=1,
                    initializer=_worker_start, initargs=(threads, os.getpid()))


#: Said of a worker that died, in sweep.csv: the likeliest causes, the last the one a new user meets.
_WORKER_DIED = (" (a worker process died: killed, out of memory, or started by a script that calls smsdem.sweep "
                "outside `if __name__ == \"__main__\":`, which each worker runs again; the worker's own error went to the "
                "sweep's standard error)")


def _check_not_starting_a_worker(what: str) -> None:
    """Refuse to start a pool in a spawned worker that is still importing the user's script (a
    script without the __main__ guard runs its sweep again there): say so, where multiprocessing
    would say something about bootstrapping and the sweep would record every case as failed."""
    if getattr(multiprocessing.current_process(), "_inheriting", False):  # multiprocessing's own test of it
        raise RuntimeError(f"smsdem.sweeps.{what} was called while a worker process was starting: the script that "
                           "calls it must do so under `if __name__ == \"__main__\":`, since each spawned worker "
                           "imports the script again")


def _worker_start(threads: int, sweep: int) -> None:
    """In a worker, before any case: its share of the cores, each warning one line, as the
    command shows its own (the case's are in sweep.csv too), and an end with the `sweep`'s
    process (its pid)."""
    os.environ["RAYON_NUM_THREADS"] = str(threads)
    warnings.showwarning = show_warning
    _idle()
    _end_with(sweep)


#: Linux's prctl option that sends the calling process a signal when its parent dies.
_PR_SET_PDEATHSIG = 1


def _end_with(sweep: int) -> None:
    """On Linux, a SIGTERM to this worker when the `sweep` that spawned it dies (a SIGKILL, the
    out-of-memory killer): its case saves and stops as at a SIGTERM to the sweep, where it would
    otherwise cut on for hours into a folder nothing watches. (Elsewhere, or where prctl is not to
    be had, it runs its case out.)

    The signal comes when the thread that spawned the worker ends, not only the process: the
    pool's first workers are spawned by the thread that submits, the replacements (a fresh worker
    a case) by the pool's manager thread, and CPython's manager thread ends only once it has joined
    every worker (at shutdown, or after killing them in a broken pool)."""
    if not sys.platform.startswith("linux"):
        return
    import ctypes

    try:
        libc = ctypes.CDLL(None, use_errno=True)
        if libc.prctl(_PR_SET_PDEATHSIG, signal.SIGTERM) != 0:
            return
    except (OSError, AttributeError):
        return
    if os.getppid() != sweep:  # died before the line above: no signal comes now
        os.kill(os.getpid(), signal.SIGTERM)


def _idle() -> None:
    """A worker waiting for a case: a Ctrl-C (which reaches the whole process group) is the
    sweep's to answer, and a SIGTERM ends the worker; either, raised in the pool's queue, printed a
    traceback of multiprocessing's internals. (A worker still importing smsdem, the half second
    after a case ends and its replacement starts, answers a Ctrl-C as Python does.)"""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _busy(fn, *args, **kwargs):
    """`fn` in a worker, which stops it at a Ctrl-C or a SIGTERM (a scheduler's kill of the job):
    a case saves its records. Done, the worker ignores both while it sends its result back, and
    then ends (a fresh worker a task)."""
    signal.signal(signal.SIGINT, signal.default_int_handler)
    signal.signal(signal.SIGTERM, stop_as_ctrl_c)
    try:
        return fn(*args, **kwargs)
    finally:
        signal.signal(signal.SIGINT, signal.SIG_IGN)
        signal.signal(signal.SIGTERM, signal.SIG_IGN)


class _Workers(cf.ProcessPoolExecutor):
    """local_executor's pool: its workers answer signals while they run a task (_busy) alone."""

    def submit(self, fn, /, *args, **kwargs):
        return super().submit(_busy, fn, *args, **kwargs)


def _terminate_workers(pool) -> None:
    """Pass a SIGTERM on to each worker of our `pool`, whose case then saves and stops, as a
    Ctrl-C at the terminal (which reaches the whole process group) does: a SIGTERM to the sweep
    alone would otherwise wait, in the pool's shutdown, for every running case to finish. A
    worker that had one already ignores this one (stop_as_ctrl_c)."""
    for process in list((getattr(pool, "_processes", None) or {}).values()):  # the pool's own map of its workers
        with contextlib.suppress(OSError):  # gone already
            os.kill(process.pid, signal.SIGTERM)


def as_executor(executor):
    """A concurrent.futures executor for `executor`: a Dask Client becomes its executor (tasks
    not deduplicated). A process pool that forks its workers is refused: a child forked after
    this process ran the core inherits the core's thread-pool locks held by threads it does not
    have, and waits on them for ever."""
    if hasattr(executor, "get_executor"):
        return executor.get_executor(pure=False)
    if not isinstance(executor, cf.Executor) and not hasattr(executor, "submit"):
        raise ValueError(f"executor: a concurrent.futures.Executor or a dask.distributed.Client, got {type(executor).__name__}")
    context = getattr(executor, "_mp_context", None)
    if isinstance(executor, cf.ProcessPoolExecutor) and context is not None and context.get_start_method() == "fork":
        raise ValueError("executor: a process pool that forks its workers hangs once this process has run the core; "
                         "make it with mp_context=multiprocessing.get_context(\"spawn\"), or use smsdem.sweeps.local_executor()")
    return executor


def sweep(cases, out, *, executor=None, workers: int | None = None, retries: int = 1, progress: bool = True,
          figures: bool = True, along: str | None = None) -> SweepResult:
    """Run `cases` (smsdem.Case objects or mappings of their fields, e.g. {"rock": "white",
    "pressure": "30MPa"}; or a mapping of folder names to either) into `out`/<name>/ and collect
    one table, `out`/sweep.csv, and the trend figures against what the finished cases vary (the
    pressure, else the depth, speed, rake angle, ...; or the case field `along`, e.g. "depth") in
    `out`/figures/ (`trend_figures`; not if `figures` is False). Run again into the same `out`,
    it skips the cases finished there and goes on with the others; a case given a longer
    distance under the name of one cut there (a mapping's name) is cut further from its end.

    Parameters
    ----------
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where the cases run; default a pool of `workers` spawned processes on this machine, each
        with cores / workers threads for a case that names no count (smsdem.sweeps.local_executor).
    workers : int, optional
        Processes of the default pool; default the core count. 1 runs the cases one after another
        in this process, with all the cores and a progress bar each.
    retries : int
        Further tries of a case whose run raised, before it is recorded as failed; none for bad
        input (ValueError) or a divergence, which the same case would meet again (a ValueError of
        the machine's, such as no GPU on a Dask worker for backend="gpu", is not retried either).
    progress : bool
        Print a line as each case ends.
    figures : bool
        Draw the trend figures (False: sweep.csv alone).
    along : str, optional
        The case field the trend figures run along (a key of smsdem.trends.SWEEP_AXES, e.g.
        "depth"); default the first of them the finished cases vary. Kept in sweep.json for
        `redraw`.
    """
    from .trends import check_along

    _check_not_starting_a_worker("sweep")
    check.whole("retries", retries, minimum=0)
    along = check_along(along)
    if workers is not None:
        check.whole("workers", workers)
    todo = named(cases)
    if not todo:
        raise ValueError("cases: none given")
    own = executor is None
    inline = own and workers == 1
    given = None if own else as_executor(executor)  # a forking pool refused before anything is written
    out = Path(out)
    # (The same case cut further goes on from the end of the cut there, as Case.run's resume does.)
    clashes = [f"{out / name} ({'; '.join(d)})" for name, case in todo.items()
               if (d := case.differences(out / name)) and not case.extends(out / name)]
    if clashes:
        raise ValueError(f"out: folders hold runs of other cases than these: {', '.join(clashes)}; run into another "
                         "folder, or remove those")
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / SETTINGS, {"along": along})
    pool: list[cf.Executor] = []
    rows: dict[str, dict] = {}
    attempts = dict.fromkeys(todo, 0)
    tried_before = attempts_in(out / TABLE)
    running = {}

    def submit(name):
        attempts[name] += 1
        if progress and inline:
            print(f"== {name}", flush=True)
        args = (run_case, asdict(todo[name]), str(out / name), attempts[name], progress and inline)
        try:
            future = pool[0].submit(*args)
        except cf.BrokenExecutor:
            # A worker of our pool died (killed, out of memory): every case it held failed with it;
            # a new pool runs the retries.
            if not own or inline:
                raise
            pool[0] = local_executor(workers)
            future = pool[0].submit(*args)
        running[future] = name

    def record(name, status, error=None, summary=None):
        rows[name] = row(name, todo[name], status, attempts[name], error, summary)
        write_table(out / TABLE, [rows[k] for k in todo if k in rows])
        if progress:
            what = f"failed: {error.splitlines()[0]}" if error else status  # (a note follows the error's line)
            print(f"[{len(rows)}/{len(todo)}] {name}: {what}", flush=True)

    try:
        pending = []
        for name in todo:
            summary = finished(out / name) if todo[name].done_in(out / name) else None
            if summary is not None:
                attempts[name] = tried_before.get(name)  # not run now: its count is the run's that finished it
                record(name, "done", summary=summary)
            else:
                (out / name / FAILURE).unlink(missing_ok=True)
                pending.append(name)
        if own and not inline:
            # Sized on what is left to run, so that each case of a rerun gets its share of the cores.
            workers = min(workers or os.cpu_count() or 1, max(1, len(pending)))
        pool.append(InProcess() if inline else local_executor(workers) if own else given)
        # Our pool gets no more cases than it has workers, so that a Ctrl-C starts none: a process
        # pool has already handed the next queued case to a worker, which shutdown cannot cancel.
        # A given executor (a Dask cluster) queues them all itself.
        limit = 1 if inline else workers if own else len(pending)
        while pending or running:
            while pending and len(running) < limit:
                submit(pending.pop(0))
            done, _ = cf.wait(running, return_when=cf.FIRST_COMPLETED)
            for future in done:
                name = running.pop(future)
                try:
                    record(name, "done", summary=future.result())
                except CaseInterrupted as e:
                    raise KeyboardInterrupt(str(e)) from None
                except Exception as e:  # the case's own error, or its worker's death
                    # The same case gives the same numbers: bad input or a divergence would only recur.
                    if attempts[name] <= retries and not isinstance(e, (ValueError, DivergenceError)):
                        pending.insert(0, name)
                        continue
                    error = "".join(traceback.format_exception_only(e)).strip()
                    if isinstance(e, cf.BrokenExecutor):
                        error += _WORKER_DIED
                    (out / name).mkdir(parents=True, exist_ok=True)
                    write_json(out / name / FAILURE, {"error": error, "attempts": attempts[name]})
                    record(name, "failed", error=error)
    except Terminated:
        if own and pool:
            _terminate_workers(pool[0])
        raise
    finally:
        if own and pool:
            pool[0].shutdown(wait=True, cancel_futures=True)
    ordered = [rows[k] for k in todo if k in rows]
    try:
        drawn = trend_figures(ordered, out / FIGURES, along) if figures else []
    except Exception as e:  # derived from sweep.csv, which holds every case: a figure never costs the sweep
        warnings.warn(f"the trend figures could not be drawn ({type(e).__name__}: {e}); sweep.csv holds every case",
                      RuntimeWarning, stacklevel=2)
        drawn = []
    return SweepResult(rows=ordered, table=out / TABLE, failed=[r["case"] for r in ordered if r["status"] == "failed"],
                       figures=drawn)
