"""Result folders: what other tools open (JSON, CSV for pandas, VTK for ParaView, PNG) and
result.npz, from which `Result.load` rebuilds the result exactly.

    DIR/summary.json            the numbers of the run (Result.summary)
    DIR/force_history.csv       time_s, distance_m, fx_n_per_m, fy_n_per_m, engaged, peak
    DIR/cracks.csv              one row per broken bond
    DIR/fragments.csv           one row per chip, largest first
    DIR/snapshots/*.vtp         particles, bonds, cracks so far and the cutter at each snapshot
    DIR/snapshots.pvd           the ParaView collection of them (open this one)
    DIR/figures/*.png           the paper's figures for this run
    DIR/result.npz              every array, for Result.load
"""

from __future__ import annotations

import contextlib
import csv
import errno
import json
import os
import re
import shutil
import tokenize
import zipfile
import zlib
from dataclasses import fields
from pathlib import Path

import numpy as np

from . import vtk
from .cutting import Snapshot

#: What a run writes into its result folder. Each writes one of the first four before anything else
#: of note (a cut its case.json, a calibration its trials), so a folder holding one of them holds an
#: earlier run.
_RUN_MARKERS = ("summary.json", "case.json", "checkpoint.npz", "trials.jsonl")
_RUN_FILES = (*_RUN_MARKERS, "result.npz", "force_history.csv", "cracks.csv", "fragments.csv", "snapshots.pvd", "curve.csv",
              "rock.json")
#: The lab tests' per-confinement files, and the names a write killed midway leaves beside a run's
#: file (_beside, _create), those only: a user's notes.json.tmp is not the run's.
_RUN_PATTERNS = ("curve_*Pa.csv", "cracks_*Pa.csv", "curve_*Pa.csv.tmp", "cracks_*Pa.csv.tmp", "case.json.*.tmp",
                 "snapshots_*Pa.pvd", "snapshots_*Pa.pvd.tmp",
                 *(f"{name}.tmp" for name in _RUN_FILES), *(f"{name}.tmp.npz" for name in _RUN_FILES if name.endswith(".npz")))
_RUN_FOLDERS = ("figures", "snapshots")

_SNAPSHOT_ARRAYS = ("positions", "velocities", "pore_pressure", "boundary", "fragment", "bond_intact", "cutter")


@contextlib.contextmanager
def _beside(path: Path, suffix: str = ".tmp"):
    """A name beside `path` to write, renamed to `path` once written: a run killed mid-write leaves
    the old file or the new one, never half. A write that fails (a full disk) removes its part."""
    tmp = path.with_name(path.name + suffix)
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            tmp.unlink()
        raise


def write_json(path: Path, data: dict) -> None:
    """Write `data` JSON-ready (json_ready: no NaN tokens, which JSON readers other than Python's
    refuse), atomically (_beside)."""
    with _beside(path) as tmp:
        tmp.write_text(_json_text(data))


def json_ready(v):
    """A JSON-ready copy of `v`: numpy scalars and arrays as Python numbers, strings and lists, NaN
    and infinities as None (JSON has neither), in dicts, lists and tuples too."""
    if isinstance(v, dict):
        return {k: json_ready(x) for k, x in v.items()}
    if isinstance(v, np.ndarray) and v.ndim == 0:
        return json_ready(v.item())
    if isinstance(v, (list, tuple, np.ndarray)):
        return [json_ready(x) for x in v]
    if isinstance(v, np.str_):
        return str(v)
    if isinstance(v, (bool, np.bool_)):
        return bool(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if np.isfinite(v) else None
    if isinstance(v, np.integer):
        return int(v)
    return v


def _json_text(data: dict) -> str:
    return json.dumps(json_ready(data), indent=2, allow_nan=False) + "\n"


def make_room_for_run(out: Path, name: str, *, overwrite: bool, resume: str, replace: str) -> None:
    """Refuse a folder `out` that holds an earlier run, whose results a new run would replace and
    mix with its own files, naming the parameter `name`, the way to go on with that run (`resume`,
    said only where there is a cut's case.json to go on from) and the one to replace it
    (`replace`); with `overwrite`, remove that run's files instead: the files a run writes, and its
    figures/ and snapshots/ folders whole, with anything else put in them; nothing else of `out`."""
    held = [marker for marker in _RUN_MARKERS if (out / marker).exists()]
    if held and not overwrite:
        instead = resume if "case.json" in held else ""
        raise ValueError(f"{name}: {out} holds an earlier run ({', '.join(held)}); give another folder{instead} or "
                         f"{replace} to replace it")
    if held:
        for file in _RUN_FILES:
            (out / file).unlink(missing_ok=True)
        for pattern in _RUN_PATTERNS:
            for stale in out.glob(pattern):
                stale.unlink()
        for folder in _RUN_FOLDERS:
            shutil.rmtree(out / folder, ignore_errors=True)


def only_claimed(out: Path) -> bool:
    """Whether `out` holds a case's claim (its case.json) and nothing a run wrote after it: what a
    run killed in its packing leaves."""
    return (out / "case.json").exists() and not any((out / f).exists() for f in _RUN_FILES if f != "case.json")


def claim_folder(out: Path, name: str, case: dict) -> Path | None:
    """Make `out` this run's before any work: write its case.json there only if none is, in one
    step, so of two runs started into one folder at once the second is refused, not mixed with the
    first (make_room_for_run looks before either has written). A folder that cannot be written is
    refused here too, naming the parameter `name`, not after the packing's minutes. Returns the
    outermost folder it made, None if `out` was there (release_folder undoes the claim)."""
    missing = [f for f in (out, *out.parents) if not f.exists()]
    made = missing[-1] if missing else None
    try:
        out.mkdir(parents=True, exist_ok=True)
        _create(out / "case.json", _json_text(case))
    except FileExistsError as e:
        release_folder(out, made, claimed=False)
        if e.filename2 is None and Path(e.filename) != out / "case.json":  # `out` is a file: mkdir's
            raise ValueError(f"{name}: cannot write into {out} ({e.strerror})") from None
        raise ValueError(f"{name}: another run began in {out} at the same time (its case.json appeared after this "
                         "one looked); give another folder") from None
    except OSError as e:
        release_folder(out, made, claimed=False)
        raise ValueError(f"{name}: cannot write into {out} ({e.strerror})") from None
    return made


def _create(path: Path, text: str) -> None:
    """Write `path`, which must not exist (FileExistsError), whole: written beside it, then linked
    (a link fails where the name exists). Where the file system has no links (FAT, some network
    mounts), created exclusively and written."""
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    try:
        tmp.write_text(text)
        os.link(tmp, path)
    except FileExistsError:
        raise
    except OSError as e:
        if e.errno not in (errno.EPERM, errno.ENOTSUP, errno.EOPNOTSUPP, errno.EXDEV, errno.ENOSYS, errno.EMLINK):
            raise
        with open(path, "x") as f:
            f.write(text)
    finally:
        with contextlib.suppress(OSError):  # none there, or no folder to hold it
            tmp.unlink()


def release_folder(out: Path, made: Path | None, *, claimed: bool = True) -> None:
    """Undo claim_folder, which made the folders up to `made` (and, if `claimed`, wrote case.json),
    where the run never began (its input refused after the packing, a Ctrl-C in it): the folders as
    they were, so the same command may be given again."""
    if claimed:
        (out / "case.json").unlink(missing_ok=True)
    if made is not None:
        for folder in (out, *out.parents):
            with contextlib.suppress(OSError):  # something else was put in it meanwhile
                folder.rmdir()
            if folder == made:
                break


#: What tells one run from another in its summary: what it was asked, how far it went and its wall
#: time, never equal for two runs. Not the numbers derived from its records, which a later smsdem
#: may derive otherwise (a warning more) for the same run.
_RUN_IDENTITY = ("case", "steps", "wall_time_s")


def replace_other_run(out: Path, result, overwrite: bool) -> None:
    """Refuse a folder `out` holding a run that is not `result` (its summary.json is another's, or
    there is none beside a case.json, checkpoint or calibration), or with `overwrite` remove that
    run's files: saving `result` there would leave them describing another run beside its numbers."""
    try:
        stored = json.loads((out / "summary.json").read_text())
    except (OSError, ValueError):
        stored = None
    now = json.loads(_json_text(result.summary()))  # as the file would hold it
    if isinstance(stored, dict) and all(k in stored and stored[k] == now[k] for k in _RUN_IDENTITY):
        return
    make_room_for_run(out, "directory", overwrite=overwrite, resume="", replace="overwrite=True")


def write_csv(path: Path, header: list[str], columns: list) -> None:
    """One column per entry of `columns` (equal lengths), atomically (_beside)."""
    with _beside(path) as tmp, open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(zip(*[np.asarray(c).tolist() for c in columns]))


def save(result, directory, *, figures: bool = True, snapshots: bool = True) -> Path:
    """Write `result` into `directory` (created if needed); see the module's docstring. Saved over
    an earlier result, it leaves none of that result's files beside its own: with `figures` or
    `snapshots` False, the earlier result's figures or snapshots are removed (result.npz holds
    the snapshots; `load` then `save` draws and writes them again)."""
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    _save_arrays(result, out / "result.npz")
    _save_tables(result, out)
    if snapshots:
        _save_snapshots(result, out)
    else:
        _remove_snapshots(out / "snapshots", keep=0)
        (out / "snapshots.pvd").unlink(missing_ok=True)
    if figures or (out / "figures").exists():
        # matplotlib only where there are figures to draw or to remove: a checkpoint's flush has none.
        from . import plot

        if figures:
            plot.save_figures(result, out / "figures")
        else:
            plot.remove_figures(out / "figures")
    write_json(out / "summary.json", result.summary())
    return out


def _save_tables(result, out: Path) -> None:
    for name, columns in result.tables().items():
        write_csv(out / f"{name}.csv", list(columns), list(columns.values()))


def _save_snapshots(result, out: Path) -> None:
    folder = out / "snapshots"
    folder.mkdir(exist_ok=True)
    entries = []
    c = result.cracks
    for k, s in enumerate(result.snapshots):
        # The arrays' names carry their units, as the CSV columns' do; each file its time and cut.
        when = {"TimeValue": s.time, "distance_m": s.distance}
        fields_ = {"velocity_m_per_s": s.velocities, "fragment": s.fragment,
                   "chip": result.on_chips(k), "soft": result.soft, "fixed": result.fixed}
        if s.pore_pressure is not None:
            # The excess too: what ParaView colours a cut's suction and compression by, the ambient's 0.
            fields_.update(pore_pressure_pa=s.pore_pressure, boundary=s.boundary,
                           excess_pore_pressure_pa=s.pore_pressure - result.case["ambient_pressure_pa"])
        names = write_state(folder, f"{k:04d}", s.positions, result.radii, fields_, result.bond_pairs, s.bond_intact,
                            c[c["time"] <= s.time], when)
        names.append(f"cutter_{k:04d}.vtp")
        vtk.write_polygon(folder / names[-1], s.cutter, when)
        entries += [(s.time, part, f"snapshots/{name}") for part, name in enumerate(names)]
    # Those of an earlier, longer result saved here would lie beside these as if of this run.
    _remove_snapshots(folder, keep=len(result.snapshots))
    vtk.write_collection(out / "snapshots.pvd", entries)


def write_state(folder: Path, tag: str, positions, radii, fields: dict, bond_pairs, bond_intact, cracks,
                when: dict) -> list[str]:
    """One state for ParaView in `folder`: particles_<tag>.vtp (with `fields`), bonds_<tag>.vtp
    (the intact bonds) and cracks_<tag>.vtp (`cracks`, Simulation.cracks rows), each with the
    FieldData `when`. Returns the files' names."""
    names = [f"particles_{tag}.vtp", f"bonds_{tag}.vtp", f"cracks_{tag}.vtp"]
    vtk.write_particles(folder / names[0], positions, radii, fields, when)
    # The intact bonds alone: a broken one drawn between its grains, flown apart, crosses the block.
    intact = np.flatnonzero(bond_intact)
    vtk.write_bonds(folder / names[1], positions, np.asarray(bond_pairs)[intact], {"bond": intact}, when)
    vtk.write_cracks(folder / names[2], np.column_stack([cracks["x"], cracks["y"]]),
                     {"tensile": cracks["mode"] == "tensile", "time_s": cracks["time"], "step": cracks["step"],
                      "normal": np.column_stack([cracks["nx"], cracks["ny"]])}, when)
    return names


def _remove_snapshots(folder: Path, keep: int) -> None:
    """The numbered snapshot files in `folder` from the `keep`-th on."""
    for stale in folder.glob("*_*.vtp"):
        number = re.fullmatch(r"(particles|bonds|cracks|cutter)_(\d{4,})", stale.stem)
        if number and int(number[2]) >= keep:
            stale.unlink()


def snapshot_arrays(snapshots) -> dict:
    """The snapshots as named arrays (for an .npz); `read_snapshots` reverses it."""
    arrays = {}
    for k, s in enumerate(snapshots):
        arrays[f"snapshot_{k}_time"] = np.array([s.time, s.distance])
        for name in _SNAPSHOT_ARRAYS:
            value = getattr(s, name)
            if value is not None:
                arrays[f"snapshot_{k}_{name}"] = value
    return arrays


def read_snapshots(z, count: int) -> list:
    """`count` snapshots from the arrays `snapshot_arrays` wrote (an open .npz)."""
    snapshots = []
    for k in range(count):
        t, d = z[f"snapshot_{k}_time"]
        parts = {name: z[f"snapshot_{k}_{name}"] if f"snapshot_{k}_{name}" in z else None for name in _SNAPSHOT_ARRAYS}
        snapshots.append(Snapshot(time=float(t), distance=float(d), **parts))
    return snapshots


#: What numpy and zipfile raise on a damaged .npz (numpy parses each array's header as Python; an
#: entry whose header a damaged byte marks as encrypted or compressed by another method raises
#: RuntimeError or NotImplementedError in zipfile).
_DAMAGED = (OSError, EOFError, KeyError, TypeError, ValueError, SyntaxError, tokenize.TokenError, UnicodeDecodeError,
            zipfile.BadZipFile, zlib.error, NotImplementedError, RuntimeError)


@contextlib.contextmanager
def reading_npz(path: Path, what: str):
    """Open the .npz at `path`; any damage found while reading it inside the block becomes a
    ValueError naming the file and `what` it should have been; a missing file, FileNotFoundError."""
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such file")
    if not zipfile.is_zipfile(path):
        raise ValueError(f"{path}: not a readable {what} (not an .npz archive)")
    try:
        with np.load(path, allow_pickle=False) as z:
            yield z
    except _DAMAGED as e:
        raise ValueError(f"{path}: not a readable {what} ({type(e).__name__}: {e})") from None


def write_npz(path: Path, arrays: dict) -> None:
    """Compressed .npz, atomically (_beside; numpy would add .npz to another name)."""
    with _beside(path, ".tmp.npz") as tmp:
        np.savez_compressed(tmp, **arrays)


def _save_arrays(result, path: Path) -> None:
    arrays = {name: getattr(result, name) for name in
              ("time", "distance", "tool_force", "cracks", "radii", "soft", "fixed", "initial_positions", "bond_pairs")}
    arrays.update(snapshot_arrays(result.snapshots))
    meta = {"case": result.case, "run": result.run, "snapshots": len(result.snapshots)}
    arrays["meta"] = np.array(json.dumps(meta))
    write_npz(path, arrays)


def load(directory):
    """The Result saved in `directory` by `save`."""
    from .result import Result

    path = Path(directory) / "result.npz"
    if not path.exists():
        raise FileNotFoundError(f"{directory}: no result.npz here; is it a folder written by Result.save?")
    with reading_npz(path, "smsdem result") as z:
        meta = json.loads(str(z["meta"]))
        snapshots = read_snapshots(z, meta["snapshots"])
        names = [f.name for f in fields(Result) if f.init and f.name not in ("case", "run", "snapshots")]
        return Result(case=meta["case"], run=meta["run"], snapshots=snapshots, **{n: z[n] for n in names})
