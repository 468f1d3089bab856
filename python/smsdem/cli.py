"""The `smsdem` command (also `python -m smsdem`)."""

from __future__ import annotations

import argparse
import contextlib
import re
import sys
import tomllib
import warnings
from pathlib import Path

from . import __version__
from . import _validate as check
from .backend import BACKENDS
from .errors import show_warning
from .io import make_room_for_run, write_csv, write_json as _write_json
from .materials import ROCKS
from .units import quantity

#: The built-in reduced case `smsdem cut` runs with no arguments: the black sample at 20 MPa, the
#: paper's geometry at a fifth of its size (60 x 24 mm, 3 mm deep), 20 mm of cut (a few minutes).
DEFAULT_CUT = {"rock": "black", "pressure": "20MPa", "scale": 0.2, "speed": 1.0}



def _folder(path, option: str = "--out", *, overwrite: bool | None = None, resume: str = "") -> Path:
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


def _save(out: Path, result, summary: dict, curves: dict, seed: int) -> Path:
    """Write each curve (file name -> (column names, columns): crack counts stay whole numbers),
    summary.json with the packing's `seed` (what reruns the test) and the lab test's figures
    (figures/*.png) of `result` into `out`."""
    from .lab_figures import save_lab_figures

    out.mkdir(parents=True, exist_ok=True)
    for name, (header, columns) in curves.items():
        write_csv(out / name, header, columns)
    _write_json(out / "summary.json", {**summary, "seed": seed})
    save_lab_figures(result, out / "figures")
    return out


def _lab_ucs(args) -> int:
    from .lab import platen_keyword, uniaxial_compression

    out = _folder(args.out, overwrite=args.overwrite)
    result = uniaxial_compression(
        ROCKS[args.rock], width=args.width, height=args.height, seed=args.seed, **platen_keyword(args.platen_speed),
        progress=not args.quiet,
    )
    s = result.summary()
    curve = (["axial_strain", "lateral_strain", "axial_stress_pa", "cracks_tensile", "cracks_shear", "gauge_strain"],
             [result.axial_strain, result.lateral_strain, result.axial_stress, result.cracks_tensile, result.cracks_shear,
              result.gauge_strain])
    _save(out, result, s, {"curve.csv": curve}, args.seed)
    print(f"UCS {s['ucs_pa'] / 1e6:.2f} MPa, E {s['young_modulus_pa'] / 1e9:.2f} GPa, nu {s['poisson_ratio']:.3f} "
          f"(between the specimen's gauge bands {s['young_modulus_gauge_pa'] / 1e9:.2f} GPa, {s['poisson_ratio_gauge']:.3f}); "
          f"wrote {out / 'summary.json'}, {out / 'curve.csv'} and figures/")
    return 0


def _si(unit: str):
    """An argparse type: an SI number in `unit`, or one with a unit suffix (units.quantity)."""
    def parse(text: str) -> float:
        try:
            return quantity("value", text, unit)
        except ValueError as e:
            raise argparse.ArgumentTypeError(str(e).removeprefix("value: ")) from None

    return parse


def _jaw_ratio(text: str) -> float | None:
    """--jaw-ratio: a number, or 'flat' (None: flat platens)."""
    return None if text == "flat" else float(text)


def _lab_brazilian(args) -> int:
    from .lab import brazilian, platen_keyword

    out = _folder(args.out, overwrite=args.overwrite)
    result = brazilian(ROCKS[args.rock], diameter=args.diameter, seed=args.seed, jaw_ratio=args.jaw_ratio,
                       **platen_keyword(args.platen_speed), progress=not args.quiet)
    curve = (["closure_m", "force_n_per_m", "cracks_tensile", "cracks_shear"],
             [result.closure, result.force, result.cracks_tensile, result.cracks_shear])
    _save(out, result, result.summary(), {"curve.csv": curve}, args.seed)
    print(f"tensile strength {result.tensile_strength_pa / 1e6:.3f} MPa; wrote {out / 'summary.json'}, {out / 'curve.csv'} and figures/")
    return 0


def _lab_biaxial(args) -> int:
    from .lab import biaxial, platen_keyword

    confining = _stresses("lab biaxial", args.confining)
    out = _folder(args.out, overwrite=args.overwrite)
    result = biaxial(ROCKS[args.rock], confining, width=args.width, height=args.height, seed=args.seed,
                     **platen_keyword(args.platen_speed), progress=not args.quiet)
    header = ["axial_strain", "axial_stress_pa", "confining_stress_pa", "cracks_tensile", "cracks_shear"]
    s = result.summary()
    _save(out, result, s, {f"curve_{s3:.6g}Pa.csv": (header, c) for s3, c in zip(result.confining_pa, result.curves)}, args.seed)
    peaks = ", ".join(f"{p / 1e6:.2f}" for p in s["peak_stress_pa"])
    fit = ("no Mohr-Coulomb fit" if s["envelope_cohesion_pa"] is None else
           f"envelope c {s['envelope_cohesion_pa'] / 1e6:.2f} MPa, phi {s['friction_angle_deg']:.1f} deg")
    print(f"peaks {peaks} MPa; {fit}; wrote {out / 'summary.json'}, the curves and figures/")
    return 0


def _stresses(command: str, text: str) -> list[float]:
    """Comma-separated stresses ("2e6,10e6" or "2MPa,10MPa") in Pa."""
    try:
        return [quantity("--confining", v, "Pa") for v in text.split(",")]
    except ValueError as e:
        raise SystemExit(f"smsdem {command}: {e} (stresses in Pa or with a unit, separated by commas)") from None


def _calibrate(args) -> int:
    from .calibrate import Targets, calibrate

    try:
        targets = Targets.from_toml(args.targets)
    except (OSError, ValueError) as e:
        raise SystemExit(f"smsdem calibrate: --targets: {e}") from None
    confining = _stresses("calibrate", args.confining)
    if args.specimens < 1:
        raise SystemExit(f"smsdem calibrate: --specimens: at least 1, got {args.specimens}")
    if args.disks is not None and args.disks < 1:
        raise SystemExit(f"smsdem calibrate: --disks: at least 1, got {args.disks}")
    out = _folder(args.out, overwrite=args.overwrite)
    out.mkdir(parents=True, exist_ok=True)
    with _executor("calibrate", args.scheduler, _workers(args, "calibrate")) as executor:
        result = calibrate(ROCKS[args.start], targets, trials=args.trials, tolerance=args.tolerance, seed=args.seed,
                           specimens=args.specimens, disks=args.disks, confining=confining, record=out / "trials.jsonl",
                           progress=not args.quiet, executor=executor)
    _write_json(out / "summary.json", result.summary())
    print(f"{result.message}; wrote {out / 'summary.json'} and {out / 'trials.jsonl'}")
    return 0 if result.message == "all targets met" else 3


def _add_calibrate(commands) -> None:
    cal = commands.add_parser("calibrate", help="search micro parameters that meet lab targets (UCS, tensile, E, c, phi)")
    cal.add_argument("--targets", required=True, help="TOML file with ucs_pa, tensile_strength_pa, young_modulus_pa "
                                                      "and optionally cohesion_pa, friction_angle_deg")
    cal.add_argument("--out", required=True, help="folder for summary.json and trials.jsonl (one line a trial)")
    cal.add_argument("--start", choices=sorted(ROCKS), default="paper-black", help="the rock whose parameters the search starts from (default paper-black: Table 3 as printed)")
    cal.add_argument("--trials", type=int, default=20, help="most trials to run (default 20)")
    cal.add_argument("--tolerance", type=float, default=0.05, help="relative error accepted on every target (default 0.05)")
    cal.add_argument("--seed", type=int, default=0, help="packing seed (of the first specimen; default 0)")
    cal.add_argument("--specimens", type=int, default=1,
                     help="packings (seeds seed, seed + 1, ...) each trial averages over, as a lab does (default 1)")
    cal.add_argument("--disks", type=int, default=None,
                     help="Brazilian disks (seeds seed, seed + 1, ...) each trial averages over (default 4 per specimen: "
                          "one disk's tensile strength scatters by about 40 %%)")
    cal.add_argument("--confining", default="2e6,10e6",
                     help="biaxial confining stresses for a cohesion or friction-angle target, Pa, comma-separated (default 2 and 10 MPa)")
    cal.add_argument("--quiet", action="store_true", help="no line per trial")
    _add_overwrite(cal)
    _add_workers(cal, "each trial's lab tests side by side", told="1: here, on a thread a core")
    cal.set_defaults(run=_calibrate)


def _add_overwrite(parser) -> None:
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an earlier run in the result folder (refused without this: its results would be lost)")


def _add_workers(parser, what: str, default: int | None = 1, told: str = "1: here") -> None:
    """--workers (`default` None: the core count, as `told`) and --scheduler."""
    parser.add_argument("--workers", type=int, default=default, help=f"local processes ({what}; default {told})")
    parser.add_argument("--scheduler", metavar="ADDRESS",
                        help="a Dask scheduler, e.g. tcp://10.0.0.5:8786 (pip install smsdem[dask]); overrides --workers")


@contextlib.contextmanager
def _executor(command: str, scheduler: str | None, pool: int = 1):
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
        from .sweeps import local_executor

        with local_executor(pool) as executor:
            yield executor
    else:
        yield None


def _workers(args, command: str) -> int | None:
    if args.workers is not None and args.workers < 1:
        raise SystemExit(f"smsdem {command}: --workers: at least 1, got {args.workers}")
    return args.workers


def _common(parser) -> None:
    parser.add_argument("--rock", choices=sorted(ROCKS), default="black",
                        help="black, white: calibrated to the paper's Table 2 (UCS, tensile strength, E, c, phi); "
                             "paper-black, paper-white: Table 3 as printed")
    parser.add_argument("--out", required=True, help="folder for summary.json, the curves (CSV) and figures/")
    parser.add_argument("--seed", type=int, default=0, help="packing seed (default 0)")
    parser.add_argument("--platen-speed", type=_si("m/s"),
                        help="closing speed of the platens, m/s or e.g. 25mm/s (default: the test's own, 0.025 for ucs and brazilian, "
                             "0.05 for biaxial)")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    _add_overwrite(parser)


def _add_lab(commands) -> None:
    lab = commands.add_parser("lab", help="virtual lab tests on a bonded specimen")
    tests = lab.add_subparsers(title="tests", metavar="TEST", required=True, dest="test")
    ucs = tests.add_parser("ucs", help="uniaxial compression between rigid platens: UCS, E, nu")
    _common(ucs)
    ucs.add_argument("--width", type=_si("m"), default=0.025, help="specimen width, m or e.g. 25mm (default: the paper's 0.025)")
    ucs.add_argument("--height", type=_si("m"), default=0.05, help="specimen height, m or e.g. 50mm (default: the paper's 0.05)")
    ucs.set_defaults(run=_lab_ucs)
    bi = tests.add_parser("biaxial", help="biaxial compression with servo-controlled confinement: peaks, phi, the envelope's c")
    _common(bi)
    bi.add_argument("--confining", default="2e6,5e6,8e6,10e6", help="confining stresses, Pa or e.g. 2MPa, comma-separated (default 2, 5, 8 and 10 MPa)")
    bi.add_argument("--width", type=_si("m"), default=0.025, help="specimen width, m or e.g. 25mm (default: the paper's 0.025)")
    bi.add_argument("--height", type=_si("m"), default=0.05, help="specimen height, m or e.g. 50mm (default: the paper's 0.05)")
    bi.set_defaults(run=_lab_biaxial)
    split = tests.add_parser("brazilian", help="Brazilian disk between the ISRM's curved jaws: tensile strength 2F/(pi D t)")
    _common(split)
    split.add_argument("--diameter", type=_si("m"), default=0.025, help="disk diameter, m or e.g. 25mm (default: the paper's 0.025)")
    split.add_argument("--jaw-ratio", type=_jaw_ratio, default=1.5,
                       help="radius of the curved jaws over the disk's (default: the ISRM's 1.5), or 'flat' for flat platens")
    split.set_defaults(run=_lab_brazilian)


def _report(result, out) -> None:
    s = result.summary()
    kn = lambda v: "-" if v is None else f"{v / 1e3:.2f} kN/m"  # noqa: E731
    state = " (interrupted: the records so far are saved)" if s["interrupted"] else ""
    steps = s.get("diffusion_substeps") or 1
    diffusion = f" ({steps} diffusion steps an update)" if steps > 1 else ""
    print(f"cut {s['cut_distance_m'] * 1e3:.1f} mm{state}: mean force {kn(s['mean_force_n_per_m'])}, mean peak "
          f"{kn(s['mean_peak_force_n_per_m'])} ({s['peaks']} peaks), cracks {s['cracks_tensile']} tensile / "
          f"{s['cracks_shear']} shear, {s['fragments']} chips; {s['particles']} particles, fluid on "
          f"{s['backend']}{diffusion}; wrote {out}")


def _run_case(case, out, args) -> int:
    from .case import CHECKPOINT, finished
    from .errors import DivergenceError

    if args.resume:
        case.check_run_in(out)
        if finished(out) is not None:
            print(f"smsdem: the run in {out} is already complete; nothing to resume")
            return 0
        if not (out / CHECKPOINT).exists():
            print(f"smsdem: no checkpoint in {out}: the run starts afresh", file=sys.stderr)
    try:
        result = case.run(out, progress=True, resume=bool(args.resume),
                          checkpoint_every=quantity("--checkpoint-every", args.checkpoint_every, "s"))
    except DivergenceError as e:
        before = f", and {e.checkpoint} holds the state from before it" if e.checkpoint else ""
        print(f"smsdem: the run diverged: {e}; the records up to then are in {out}{before}", file=sys.stderr)
        return 4
    _report(result, out)
    return 130 if result.run["interrupted"] else 0


def _redraw(args) -> int:
    from .result import Result

    folder = Path(args.folder)
    if not (folder / "result.npz").exists():
        raise SystemExit(f"smsdem redraw: {folder}: no result.npz here; is it a result folder?")
    Result.load(folder).save(folder)
    print(f"wrote {folder / 'figures'}/ and {folder / 'snapshots.pvd'}")
    return 0


def _cut(args) -> int:
    from .case import Case

    given = {k: getattr(args, k) for k in ("rock", "pressure", "speed", "scale", "distance", "seed", "permeability", "threads",
                                           "backend")}
    if args.resume is not None:
        if any(v is not None for v in given.values()) or args.dry or args.overwrite:
            raise SystemExit("smsdem cut: --resume DIR goes on with the case run into DIR; give no other case options")
        if args.out is not None and Path(args.out).resolve() != Path(args.resume).resolve():
            raise SystemExit(f"smsdem cut: --resume {args.resume} goes on writing into {args.resume}; give no --out "
                             f"(to keep the run as it is, copy the folder and resume the copy)")
        try:
            case = Case.from_folder(args.resume)
        except ValueError as e:
            raise SystemExit(f"smsdem cut: --resume: {e}")
        return _run_case(case, Path(args.resume), args)
    values = {**DEFAULT_CUT, **{k: v for k, v in given.items() if v is not None}}
    if args.dry:
        # A dry rock feels no water pressure: the default one is left out; one given is refused.
        values.update(dry=True, pressure=given["pressure"] or 0.0)
    out = args.out or "runs/cut"
    return _run_case(Case.from_mapping(values), _folder(out, overwrite=args.overwrite, resume=f"smsdem cut --resume {out}"), args)


def _run(args) -> int:
    from .case import Case

    try:
        case = Case.from_toml(args.case, **({} if args.scale is None else {"scale": args.scale}))
    except (ValueError, OSError, tomllib.TOMLDecodeError) as e:
        raise SystemExit(f"smsdem run: {args.case}: {e}")
    out = args.out or Path("runs") / Path(args.case).stem
    return _run_case(case, _folder(out, overwrite=None if args.resume else args.overwrite,
                                   resume=f"smsdem run {args.case} --out {out} --resume"), args)


def _paper(args) -> int:
    from .paper import check_seeds, study

    scale = check.in_range("--scale", quantity("--scale", args.scale, "-"), 0.0, 1.0, "-", lo_open=True, hi_open=False)
    out = _folder(args.out)
    try:
        seeds = check_seeds([int(v) for v in args.seeds.split(",")])
    except ValueError:
        raise SystemExit(f"smsdem paper: --seeds: different whole numbers >= 0 separated by commas, got {args.seeds!r}") from None
    if args.reference is not None and not (Path(args.reference) / "summary.json").is_file():
        raise SystemExit(f"smsdem paper: --reference: {args.reference} holds no summary.json of a run")
    try:
        with _executor("paper", args.scheduler) as executor:
            report = study(scale, out, seeds=seeds, threads=args.threads, progress=not args.quiet, reference=args.reference,
                           backend=args.backend, executor=executor, workers=_workers(args, "paper"))
    except KeyboardInterrupt:
        print(f"smsdem paper: stopped; the runs so far are in {args.out}, and the same command goes on from there",
              file=sys.stderr)
        return 130
    print(f"wrote {report}")
    return 0


def _add_cutting(commands) -> None:
    cut = commands.add_parser("cut", help="a wedge cutting a rock block under water pressure (no options: a reduced case)",
                              description="Values take SI numbers or unit suffixes: 20MPa, 15mm, 1m/s.")
    cut.add_argument("--rock", choices=sorted(ROCKS), help="default black (calibrated to the paper's Table 2)")
    cut.add_argument("--pressure", help="ambient water pressure, e.g. 20MPa (default 20MPa)")
    cut.add_argument("--speed", help="cutting speed, e.g. 1m/s (default 1)")
    cut.add_argument("--scale", help="the paper's 300 x 120 mm block and 15 mm depth shrunk by this (default 0.2)")
    cut.add_argument("--distance", help="how far to cut, e.g. 100mm (default 0.1 m times the scale)")
    cut.add_argument("--seed", type=int, help="packing seed (default 1)")
    cut.add_argument("--permeability", help="rock permeability, m^2 or e.g. 100mD (default the paper's 1e-15 m^2)")
    cut.add_argument("--threads", type=int, help="worker threads (default all cores; one for a block under 1,300 particles)")
    cut.add_argument("--backend", choices=BACKENDS, help="where the pore-pressure passes run (default auto: a hardware GPU, else the CPU)")
    cut.add_argument("--dry", action="store_true", help="no pore fluid: the DEM alone, at 0 MPa")
    cut.add_argument("--out", help="result folder (default runs/cut)")
    cut.add_argument("--resume", metavar="DIR", help="go on with the run in DIR from its last checkpoint")
    _add_overwrite(cut)
    cut.add_argument("--checkpoint-every", default="10min", help="wall time between checkpoints (default 10min)")
    cut.set_defaults(run=_cut)
    run = commands.add_parser("run", help="run a case file (TOML: rock, pressure, speed, scale, distance, seed, dry, "
                                           "permeability, snapshot_interval, threads, backend)",
                              description="The keys are smsdem.Case's, and so are the defaults of those left out: the "
                                          "black rock at 0 Pa, 1 m/s, scale 1 (the paper's 300 x 120 mm block, about an "
                                          "hour a run), seed 1. Values take SI numbers or unit strings: pressure = \"30MPa\".")
    run.add_argument("case", help="the case file")
    run.add_argument("--scale", help="shrink the block and depth by this (keeps the particle sizes); 1 = the paper")
    run.add_argument("--out", help="result folder (default runs/<the case file's name>, as a sweep's)")
    run.add_argument("--resume", action="store_true", help="go on from the last checkpoint in the result folder")
    _add_overwrite(run)
    run.add_argument("--checkpoint-every", default="10min", help="wall time between checkpoints (default 10min)")
    run.set_defaults(run=_run)
    redraw = commands.add_parser("redraw", help="draw a result folder's figures and write its VTK snapshots again, "
                                                "from its result.npz (e.g. the records a killed run left)")
    redraw.add_argument("folder", help="a result folder (holding result.npz)")
    redraw.set_defaults(run=_redraw)
    paper = commands.add_parser("paper", help="the paper's study: black and white at 0, 10, 20, 30 MPa, and a report")
    paper.add_argument("--scale", default="0.2", help="geometry scale (default 0.2; 1 = the paper's, hours a run)")
    paper.add_argument("--out", default="runs/paper", help="folder for the eight runs and report.md (default runs/paper)")
    paper.add_argument("--seeds", default="1", help="packing seeds, comma-separated (default 1); several give the "
                                                    "report's means over seeds and their spread")
    paper.add_argument("--threads", type=int, help="worker threads (default all cores; one for a block under 1,300 particles)")
    paper.add_argument("--backend", choices=BACKENDS, default="auto", help="where the pore-pressure passes run (default auto)")
    paper.add_argument("--quiet", action="store_true", help="no progress bars")
    paper.add_argument("--reference", help="folder of a full-geometry black run at 0 MPa (benchmarks/cutting.py) "
                                           "to compare with cutting theory")
    # The reduced study's cases run on one core each (under 1,300 disks), so by default as many at
    # once as there are cores (244 s here one after another, 135 s two at a time, on 2 cores).
    _add_workers(paper, "the eight cases side by side, one thread each", default=None,
                 told="the core count; 1: here, one after another, with progress bars")
    paper.set_defaults(run=_paper)
    sweep = commands.add_parser("sweep", help="run a sweep file: a product of parameter lists and/or a list of cases",
                                description="A TOML file: [base] (fields every case shares), [product] (lists: every "
                                            "combination is a case), [[case]] tables, optional out = DIR.")
    sweep.add_argument("file", help="the sweep file")
    sweep.add_argument("--out", help="folder for the cases and sweep.csv (default: the file's out, else runs/<file name>)")
    sweep.add_argument("--workers", type=int, help="local processes (default the core count)")
    sweep.add_argument("--scheduler", metavar="ADDRESS", help="a Dask scheduler, e.g. tcp://10.0.0.5:8786; overrides --workers")
    sweep.add_argument("--retries", type=int, default=1, help="further tries of a failing case (default 1)")
    sweep.add_argument("--quiet", action="store_true", help="no line per case")
    sweep.set_defaults(run=_sweep)


def _sweep(args) -> int:
    from .sweeps import expand, sweep

    try:
        with open(args.file, "rb") as f:
            spec = tomllib.load(f)
        cases = expand(spec)
    except (OSError, tomllib.TOMLDecodeError, ValueError) as e:
        raise SystemExit(f"smsdem sweep: {args.file}: {e}")
    out = _folder(args.out or spec.get("out") or Path("runs") / Path(args.file).stem, "--out" if args.out else "out")
    workers = _workers(args, "sweep")
    try:
        with _executor("sweep", args.scheduler) as executor:
            result = sweep(cases, out, executor=executor, workers=workers, retries=args.retries, progress=not args.quiet)
    except KeyboardInterrupt:
        print(f"smsdem sweep: stopped; the same command goes on from {out}", file=sys.stderr)
        return 130
    drawn = f" and the trends against the pressure in {result.figures[0].parent}/" if result.figures else ""
    print(f"{len(result.rows) - len(result.failed)} of {len(result.rows)} cases done; wrote {result.table}{drawn}")
    return 3 if result.failed else 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="smsdem",
        description="Bonded-particle DEM of seafloor massive sulfide rock cut under water pressure.",
    )
    parser.add_argument("--version", action="version", version=f"smsdem {__version__}")
    # Each command's parser sets `run`, a function of the parsed arguments returning the exit code.
    commands = parser.add_subparsers(title="commands", metavar="COMMAND", dest="command")
    _add_cutting(commands)
    _add_lab(commands)
    _add_calibrate(commands)
    return parser


def _glued(argv: list[str]) -> list[str]:
    """`argv` with `--option -5MPa` as `--option=-5MPa`. argparse takes a value that starts with a
    dash for an option, unless it is a bare negative number, and says only that the option
    expected one argument; glued, the value reaches its own check, which says what is wrong."""
    out: list[str] = []
    for k, token in enumerate(argv):
        if token == "--":  # the rest is positional, as the user said
            return out + argv[k:]
        if out and out[-1].startswith("--") and "=" not in out[-1] and re.match(r"-\.?\d", token):
            out[-1] = f"{out[-1]}={token}"
        else:
            out.append(token)
    return out


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(_glued(sys.argv[1:] if argv is None else argv))
    run = getattr(args, "run", None)
    if run is None:
        parser.print_help(sys.stdout)
        return 0
    try:
        with warnings.catch_warnings():
            warnings.showwarning = show_warning
            return run(args)
    except ValueError as e:
        # A value refused (the error names it and its unit; a cut's, at the latest when its
        # simulation is built, before any step): one line, as argparse's own refusals.
        command = " ".join(filter(None, (args.command, getattr(args, "test", None))))
        raise SystemExit(f"smsdem {command}: {e}") from None
