"""What the commands share: result folders, unit-suffixed values, --overwrite, --workers and
--scheduler, and where the work runs."""

from __future__ import annotations

import argparse
import contextlib
from pathlib import Path

from ..io import make_room_for_run
from ..units import quantity


def result_folder(path, option: str = "--out", *, overwrite: bool | None = None, resume: str = "") -> Path:
    """`path` as a result folder: a file there, or a folder that cannot be made, is refused before
    any work (making it would fail only once the run is over).

    For a command that runs one thing into the folder (`overwrite` not None), a folder holding an
    earlier run is refused, as its results would be replaced and mixed with the new run's files;
    with `overwrite` that run's files are removed first. `resume` is the command that goes on
    with such a run instead."""
    out = Path(path)
    if out.exists() and not out.is_dir():
        raise ValueError(f"{option}: {out} is a file, not a folder")
    if overwrite is not None:
        # Only a cut leaves its case.json to go on from.
        instead = f", go on with it ({resume})," if resume else ""
        make_room_for_run(out, option, overwrite=overwrite, resume=instead, replace="--overwrite")
    # Made and taken away again: a run refused on its values leaves nothing behind.
    missing = [p for p in (out, *out.parents) if not p.exists()]
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise ValueError(f"{option}: cannot make the folder {out}: {e.strerror}") from None
    for made in missing:
        made.rmdir()
    return out


def rock_argument(text: str):
    """--rock: a preset's name, kept as it is, or a rock file's path, read into its Rock once
    (materials.rock_named), refused at once where it is neither."""
    from ..materials import ROCKS, rock_named

    try:
        return text if text in ROCKS else rock_named(text)
    except ValueError as e:
        raise argparse.ArgumentTypeError(str(e).removeprefix("rock: ")) from None


def add_overwrite(parser) -> None:
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an earlier run in the result folder (refused without this: its results would be lost)")


def thread_count(text: str) -> int:
    """--threads: a whole number of at least one (left out, all cores)."""
    try:
        count = int(text)
    except ValueError:
        count = 0
    if count < 1:
        raise argparse.ArgumentTypeError(f"a whole number >= 1 (leave it out for all cores), got {text!r}")
    return count


def add_threads(parser, what: str = "a block") -> None:
    parser.add_argument("--threads", type=thread_count,
                        help=f"worker threads (default all cores; one for {what} under 1,300 particles)")


def add_workers(parser, what: str, default: int | None = 1, told: str = "1: here") -> None:
    """--workers (`default` None: the core count, as `told`) and --scheduler."""
    parser.add_argument("--workers", type=int, default=default, help=f"local processes ({what}; default {told})")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a Dask scheduler, e.g. tcp://10.0.0.5:8786 (pip install smsdem[dask]); overrides --workers")


@contextlib.contextmanager
def executor_for(command: str, scheduler: str | None, pool: int = 1):
    """A Dask client for `scheduler`, else a pool of `pool` local processes when more than one,
    else None (run here); closed afterwards."""
    if scheduler:
        try:
            from distributed import Client
        except ImportError:
            raise SystemExit(f"smsdem {command}: --scheduler needs Dask: pip install smsdem[dask]") from None
        with Client(scheduler) as client:
            yield client
    elif pool > 1:
        from ..sweeps import local_executor

        with local_executor(pool) as executor:
            yield executor
    else:
        yield None


def workers_option(args, command: str) -> int | None:
    if args.workers is not None and args.workers < 1:
        raise SystemExit(f"smsdem {command}: --workers: at least 1, got {args.workers}")
    return args.workers


def si_value(unit: str):
    """An argparse type: an SI number in `unit`, or one with a unit suffix (units.quantity)."""
    def parse(text: str) -> float:
        try:
            return quantity("value", text, unit)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e).removeprefix("value: ")) from None

    return parse


def stresses(command: str, text: str) -> list[float]:
    """Comma-separated stresses ("2e6,10e6" or "2MPa,10MPa") in Pa."""
    try:
        return [quantity("--confining", v, "Pa") for v in text.split(",")]
    except ValueError as e:
        raise SystemExit(f"smsdem {command}: {e} (stresses in Pa or with a unit, separated by commas)") from None
