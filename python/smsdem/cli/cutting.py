"""`smsdem cut`, `run`, `redraw`, `paper` and `sweep`: cutting cases, one or many."""

from __future__ import annotations

import dataclasses
import shlex
import sys
import tomllib
from pathlib import Path

from .. import _validate as check
from ..backend import BACKENDS
from ..units import quantity
from .common import add_overwrite, add_threads, add_workers, executor_for, result_folder, rock_argument, workers_option

#: The built-in reduced case `smsdem cut` runs with no arguments: the black sample at 20 MPa, the
#: paper's geometry at a fifth of its size (60 x 24 mm, 3 mm deep), 20 mm of cut (a few minutes).
DEFAULT_CUT = {"rock": "black", "pressure": "20MPa", "scale": 0.2, "speed": 1.0}


def _report(result, out, again: str) -> None:
    """The run's numbers in a line or two; `again` is the command that resumes it."""
    s = result.summary()
    kn = lambda v: "-" if v is None else f"{v / 1e3:.2f} kN/m"  # noqa: E731
    state = f" (interrupted: the records so far are saved; `{again}` goes on from the last checkpoint)" if s["interrupted"] else ""
    steps = s.get("diffusion_substeps") or 1
    diffusion = f" ({steps} diffusion steps an update)" if steps > 1 else ""
    mj = lambda v: "-" if v is None else f"{v / 1e6:.3g} MJ/m^3"  # noqa: E731
    thrust = "-" if s["mean_normal_force_n_per_m"] is None else kn(-s["mean_normal_force_n_per_m"])
    shares = s.get("tool_work_shares")
    # The damping's share of SE: at 0 MPa it is most of it (README, "What it finds").
    damped = "" if shares is None else f"; the local damping took {100 * shares['damping']:.0f} % of the work"
    print(f"cut {s['cut_distance_m'] * 1e3:.1f} mm{state}: mean force {kn(s['mean_force_n_per_m'])}, mean peak "
          f"{kn(s['mean_peak_force_n_per_m'])} ({s['peaks']} peaks), thrust (-Fy) {thrust}, specific energy "
          f"{mj(s['specific_energy_groove_j_per_m3'])} per the groove ({mj(s['specific_energy_j_per_m3'])} per the chips' "
          f"area, the paper's{damped}), "
          f"cracks {s['cracks_tensile']} tensile / "
          f"{s['cracks_shear']} shear, {s['fragments']} chips ({s['fragments_in_place']} cracked free in place); "
          f"{s['particles']} particles, "
          f"{'dry' if s['backend'] == 'none' else 'fluid on ' + s['backend']}{diffusion}; wrote {out}")
    _report_theory(s["case"], kn)


def _report_theory(case: dict, kn) -> None:
    """Cutting theory for the run's tool, and why a formula is left out: a calibrated rock's lab
    values may lack what one takes."""
    from ..theory import left_out

    band = case.get("cutting_theory_n_per_m") or {}
    macro = (case.get("rock_parameters") or {}).get("macro") or {}
    why = left_out(macro, case["rake_angle_deg"], case["tool_friction"]) if "rake_angle_deg" in case else {}
    if not macro:
        print("cutting theory for this tool in the dry rock: none, the rock has no lab values (Rock.macro; "
              "smsdem.calibrate.lab_values measures them)")
        return
    given = ", ".join(f"{k.capitalize()} {kn(v)}" for k, v in band.items())
    measures = " (smsdem.calibrate.lab_values measures them)" if any("lab values" in w for w in why.values()) else ""
    left = "; ".join(f"{k.capitalize()}'s: {w}" for k, w in why.items())
    print(f"cutting theory for this tool in the dry rock (its lab values): {given or 'none'}"
          + (f"; left out {left}{measures}" if why else ""))


def _run_case(case, out, args, again: str) -> int:
    """Run `case` into `out`; `again` is the command that resumes it there."""
    from ..errors import DivergenceError

    if args.resume:
        case.check_run_in(out)
        if case.done_in(out):
            print(f"smsdem: the run in {out} is already complete; nothing to resume")
            return 0
    if not args.quiet:
        # Before the packing, which is a minute's silence at scale 1: what is about to run, and where.
        width, height = case.block
        water = "dry" if case.dry else f"at {case.pressure / 1e6:g} MPa"
        print(f"smsdem: {case.rock_name} {water}, a {width * 1e3:g} x {height * 1e3:g} mm block (scale {case.scale:g}), cut "
              f"{case.depth * 1e3:g} mm deep over {case.distance * 1e3:g} mm at {case.speed:g} m/s, into {out}"
              f"{' (resumed)' if args.resume else ''}", flush=True)
    try:
        result = case.run(out, progress=not args.quiet, resume=bool(args.resume),
                          checkpoint_every=quantity("--checkpoint-every", args.checkpoint_every, "s"))
    except DivergenceError as e:
        before = f", and {e.checkpoint} holds the state from before it" if e.checkpoint else ""
        # A note says the records could not be saved, and where the state from before it is.
        kept = "; ".join(getattr(e, "__notes__", ())) or f"the records up to then are in {out}{before}"
        print(f"smsdem: the run diverged: {e}; {kept}", file=sys.stderr)
        return 4
    _report(result, out, again)
    return 130 if result.run["interrupted"] else 0


def _redraw(args) -> int:
    from .. import io
    from ..result import Result
    from ..sweeps import TABLE, redraw

    folder = Path(args.folder)
    if (folder / TABLE).exists():
        drawn = redraw(folder, args.along)
        if drawn:
            print(f"wrote {len(drawn)} trend figures in {folder / 'figures'}/")
            return 0
        if args.along is None:
            print(f"no trend figures: the finished cases in {folder} vary nothing but the seed")
            return 0
        return 3  # an --along they do not vary has warned, and left the figures as they were
    if not (folder / "result.npz").exists():
        raise SystemExit(f"smsdem redraw: {folder}: neither result.npz nor {TABLE} here; give a result folder or a sweep's")
    if args.along is not None:
        raise SystemExit(f"smsdem redraw: --along draws a sweep's trends; {folder} is one run's result folder")
    io.save(Result.load(folder), folder)  # the folder's own run: its case.json and checkpoint stay
    print(f"wrote {folder / 'figures'}/ and {folder / 'snapshots.pvd'}")
    return 0


def _cut(args) -> int:
    from ..case import Case
    from ..case_folder import WHERE_IT_RUNS

    given = {k: getattr(args, k) for k in ("rock", "pressure", "speed", "scale", "width", "height", "distance", "depth",
                                           "tip_angle", "inclination", "tool_friction", "damping", "seed", "permeability",
                                           "crack_drainage", "threads",
                                           "backend", "snapshot_interval")}
    if args.resume is not None:
        # Where it runs may change (the numbers do not depend on it), and how far it cuts (on from
        # where it ended); what it runs may not.
        where = {k: given.pop(k) for k in (*WHERE_IT_RUNS, "distance") if given[k] is not None}
        if any(v is not None for v in given.values()) or args.dry or args.overwrite:
            raise SystemExit("smsdem cut: --resume DIR goes on with the case run into DIR; give no other case options "
                             f"than where it runs ({', '.join('--' + k for k in WHERE_IT_RUNS)}) and a longer --distance")
        if args.out is not None and Path(args.out).resolve() != Path(args.resume).resolve():
            raise SystemExit(f"smsdem cut: --resume {args.resume} goes on writing into {args.resume}; give no --out "
                             f"(to keep the run as it is, copy the folder and resume the copy)")
        try:
            case = dataclasses.replace(Case.from_folder(args.resume), **where)
        except ValueError as e:
            raise SystemExit(f"smsdem cut: --resume: {e}")
        return _run_case(case, Path(args.resume), args, f"smsdem cut --resume {shlex.quote(args.resume)}")
    values = {**DEFAULT_CUT, **{k: v for k, v in given.items() if v is not None}}
    if args.dry:
        # A dry rock feels no water pressure: the default one is left out; one given is refused.
        values.update(dry=True, pressure=given["pressure"] or 0.0)
    out = args.out or "runs/cut"
    again = f"smsdem cut --resume {shlex.quote(str(out))}"
    case = Case.from_mapping(values)
    return _run_case(case, _room(case, out, args, again), args, again)


def _run(args) -> int:
    from ..case import Case

    try:
        case = Case.from_toml(args.case, **({} if args.scale is None else {"scale": args.scale}))
    except (ValueError, OSError, tomllib.TOMLDecodeError) as e:
        raise SystemExit(f"smsdem run: {args.case}: {e}")
    out = args.out or Path("runs") / Path(args.case).stem
    again = f"smsdem run {shlex.quote(args.case)} --out {shlex.quote(str(out))} --resume"
    return _run_case(case, _room(case, out, args, again), args, again)


def _room(case, out, args, again: str) -> Path:
    """The folder `case` runs into, where an earlier run is refused (with --overwrite, removed),
    but for this case's own claim, left by a run of it killed in its packing: begun again."""
    from ..io import only_claimed

    begun_again = not args.overwrite and only_claimed(Path(out)) and not case.differences(out)
    return result_folder(out, overwrite=None if args.resume or begun_again else args.overwrite, resume=again)


def _paper(args) -> int:
    from ..paper import check_seeds, study

    scale = check.in_range("--scale", quantity("--scale", args.scale, "-"), 0.0, 1.0, "-", lo_open=True, hi_open=False)
    out = result_folder(args.out)
    try:
        seeds = check_seeds([int(v) for v in args.seeds.split(",")])
    except ValueError:
        raise SystemExit(f"smsdem paper: --seeds: different whole numbers >= 0 separated by commas, got {args.seeds!r}") from None
    if args.reference is not None and not (Path(args.reference) / "summary.json").is_file():
        raise SystemExit(f"smsdem paper: --reference: {args.reference} holds no summary.json of a run")
    try:
        with executor_for("paper", args.scheduler) as executor:
            report = study(scale, out, seeds=seeds, threads=args.threads, progress=not args.quiet, reference=args.reference,
                           backend=args.backend, executor=executor, workers=workers_option(args, "paper"))
    except KeyboardInterrupt:
        print(f"smsdem paper: stopped; the runs so far are in {args.out}, and the same command goes on from there",
              file=sys.stderr)
        return 130
    print(f"wrote {report}")
    return 0


def _add_folder(parser, out: str, **resume) -> None:
    """A single run's folder options: --out (its help `out`), --resume (`resume` its argparse
    keywords), --overwrite and --checkpoint-every."""
    parser.add_argument("--out", help=out)
    parser.add_argument("--resume", **resume)
    add_overwrite(parser)
    parser.add_argument("--checkpoint-every", default="10min", help="wall time between checkpoints (default 10min)")
    parser.add_argument("--quiet", action="store_true", help="no progress bar, nor the line saying what runs")


def add_cutting(commands) -> None:
    cut = commands.add_parser("cut", help="a wedge cutting a rock block under water pressure (no options: a reduced case)",
                              description="Values take SI numbers or unit suffixes: 20MPa, 15mm, 1m/s.")
    cut.add_argument("--rock", type=rock_argument, help="black, white (calibrated to the paper's Table 2; default black), "
                                                       "paper-black, paper-white (Table 3 as printed) or a rock file "
                                                       "(.json as smsdem calibrate writes it, or .toml)")
    cut.add_argument("--pressure", help="ambient water pressure, e.g. 20MPa (default 20MPa)")
    cut.add_argument("--speed", help="cutting speed, e.g. 1m/s (default 1)")
    cut.add_argument("--scale", help="the paper's 300 x 120 mm block and 15 mm depth shrunk by this (default 0.2, to "
                                     "try a setup: its block cracks through; 1, 1-3 hours, is the case to tabulate)")
    cut.add_argument("--width", help="the block's width, e.g. 400mm (default 300 mm times the scale)")
    cut.add_argument("--height", help="the block's height, e.g. 240mm (default 120 mm times the scale; held at its base)")
    cut.add_argument("--distance", help="how far to cut, e.g. 100mm (default 0.1 m times the scale)")
    cut.add_argument("--depth", help="cutting depth, e.g. 5mm (default the paper's 15 mm times the scale)")
    cut.add_argument("--tip-angle", help="the wedge's angle between its faces, degrees, e.g. 60 or 60deg (default 60)")
    cut.add_argument("--inclination", help="the wedge's axis against the surface, degrees (default 45: "
                                           "rake = 90 - inclination - tip/2 = 15)")
    cut.add_argument("--tool-friction", type=float, help="Coulomb friction between the tool and the rock (default 0.5)")
    cut.add_argument("--damping", type=float, help="PFC local damping in [0, 1) (default 0.1; it takes part of the "
                                                   "tool's work: the summary's tool_work_shares)")
    cut.add_argument("--seed", type=int, help="packing seed (default 1)")
    cut.add_argument("--permeability", help="rock permeability, m^2 or e.g. 100mD (default the paper's 1e-15 m^2)")
    cut.add_argument("--crack-drainage", action="store_true", default=None,
                     help="cracks that reach the free surface fill with the sea, at its pressure (default: undrained)")
    add_threads(cut)
    cut.add_argument("--backend", choices=BACKENDS, help="where the pore-pressure passes run (default auto: a hardware GPU, else the CPU)")
    cut.add_argument("--dry", action="store_true",
                     help="no pore fluid: the DEM alone, at 0 MPa (the paper's 0 MPa case is --pressure 0, with its pore water)")
    cut.add_argument("--snapshot-interval", help="simulated time between the VTK snapshots, e.g. 1ms (default the paper's 5ms)")
    _add_folder(cut, "result folder (default runs/cut)",
                metavar="DIR", help="go on with the run in DIR from its last checkpoint (with a longer --distance: "
                                    "cut it further)")
    cut.set_defaults(run=_cut)
    run = commands.add_parser("run", help="run a case file (TOML: rock, pressure, speed, scale, width, height, distance, depth, "
                                           "tip_angle, inclination, tool_friction, damping, seed, dry, permeability, "
                                           "crack_drainage, snapshot_interval, threads, backend)",
                              description="The keys are smsdem.Case's, and so are the defaults of those left out: the "
                                          "black rock at 0 Pa, 1 m/s, scale 1 (the paper's 300 x 120 mm block, about an "
                                          "hour a run), seed 1. Values take SI numbers or unit strings: pressure = \"30MPa\".")
    run.add_argument("case", help="the case file")
    run.add_argument("--scale", help="shrink the block by this (keeps the particle sizes), and the depth and distance "
                                     "unless the file gives them; 1 = the paper")
    _add_folder(run, "result folder (default runs/<the case file's name>, as a sweep's)",
                action="store_true", help="go on from the last checkpoint in the result folder")
    run.set_defaults(run=_run)
    redraw = commands.add_parser("redraw", help="draw a result folder's figures and write its VTK snapshots again from "
                                                "its result.npz (e.g. the records a killed run left), or a sweep's "
                                                "trend figures")
    redraw.add_argument("folder", help="a result folder (holding result.npz), or a sweep's (sweep.csv): its trend figures")
    redraw.add_argument("--along", metavar="FIELD", help="a sweep's trends against this case field (e.g. depth; "
                                                        "default the first of pressure, depth, speed, ... that varies)")
    redraw.set_defaults(run=_redraw)
    paper = commands.add_parser("paper", help="the paper's study: black and white at 0, 10, 20, 30 MPa, and a report")
    paper.add_argument("--scale", default="0.2", help="geometry scale (default 0.2; 1 = the paper's, hours a run)")
    paper.add_argument("--out", default="runs/paper", help="folder for the eight runs and report.md (default runs/paper)")
    paper.add_argument("--seeds", default="1", help="packing seeds, comma-separated (default 1); several give the "
                                                    "report's means over seeds and their spread")
    add_threads(paper)
    paper.add_argument("--backend", choices=BACKENDS, default="auto", help="where the pore-pressure passes run (default auto)")
    paper.add_argument("--quiet", action="store_true", help="no progress bars")
    paper.add_argument("--reference", help="folder of a full-geometry black run at 0 MPa (benchmarks/cutting.py) "
                                           "to compare with cutting theory")
    # The reduced study's cases run on one core each (under 1,300 disks), so by default as many at
    # once as there are cores (244 s here one after another, 135 s two at a time, on 2 cores).
    add_workers(paper, "the eight cases side by side, one thread each", default=None,
                 told="the core count; 1: here, one after another, with progress bars")
    paper.set_defaults(run=_paper)
    sweep = commands.add_parser("sweep", help="run a sweep file: a product of parameter lists and/or a list of cases",
                                description="A TOML file: [base] (fields every case shares), [product] (lists: every "
                                            "combination is a case), [[case]] tables, optional out = DIR and along = "
                                            "FIELD (the trend figures' axis, e.g. \"depth\"; default the first of "
                                            "pressure, depth, speed, inclination, ... that the cases vary).")
    sweep.add_argument("file", help="the sweep file")
    sweep.add_argument("--out", help="folder for the cases, sweep.csv and figures/ (default: the file's out, else runs/<file name>)")
    add_workers(sweep, "the cases side by side", default=None, told="the core count")
    sweep.add_argument("--retries", type=int, default=1, help="further tries of a failing case (default 1)")
    sweep.add_argument("--quiet", action="store_true", help="no line per case")
    sweep.set_defaults(run=_sweep)


def _sweep(args) -> int:
    from ..sweeps import expand, sweep
    from ..trends import check_along

    try:
        with open(args.file, "rb") as f:
            spec = tomllib.load(f)
        cases = expand(spec, Path(args.file).parent)
        check_along(spec.get("along"))  # here, to be said with the file's name
    except (OSError, tomllib.TOMLDecodeError, ValueError) as e:
        raise SystemExit(f"smsdem sweep: {args.file}: {e}")
    out = result_folder(args.out or spec.get("out") or Path("runs") / Path(args.file).stem, "--out" if args.out else "out")
    workers = workers_option(args, "sweep")
    try:
        with executor_for("sweep", args.scheduler) as executor:
            result = sweep(cases, out, executor=executor, workers=workers, retries=args.retries, progress=not args.quiet,
                           along=spec.get("along"))
    except KeyboardInterrupt:
        print(f"smsdem sweep: stopped; the same command goes on from {out}", file=sys.stderr)
        return 130
    along = result.figures[0].stem.partition("_vs_")[2].replace("_", " ") if result.figures else ""
    drawn = f" and the trends against the {along} in {result.figures[0].parent}/" if result.figures else ""
    print(f"{len(result.rows) - len(result.failed)} of {len(result.rows)} cases done; wrote {result.table}{drawn}")
    return 3 if result.failed else 0
