"""`smsdem lab ucs | biaxial | brazilian` and `smsdem calibrate`."""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import contextlib

from ..io import write_json as _write_json
from ..lab_files import save
from .common import (add_overwrite, add_threads, add_workers, executor_for, result_folder, rock_argument, si_value,
                     stresses, thread_count, workers_option)


def _lab_ucs(args) -> int:
    from ..lab import uniaxial_compression
    from ..lab_loading import platen_keyword

    out = result_folder(args.out, overwrite=args.overwrite)
    result = uniaxial_compression(
        args.rock, width=args.width, height=args.height, seed=args.seed, **platen_keyword(args.platen_speed),
        progress=not args.quiet, threads=args.threads,
    )
    save(result, out)
    # From the result, not its summary, where a value the gauges could not read (NaN) is None.
    r = result
    print(f"UCS {r.ucs_pa / 1e6:.2f} MPa, E {r.young_modulus_pa / 1e9:.2f} GPa, nu {r.poisson_ratio:.3f} "
          f"(between the specimen's gauge bands {r.young_modulus_gauge_pa / 1e9:.2f} GPa, {r.poisson_ratio_gauge:.3f}); "
          f"wrote {out / 'summary.json'}, {out / 'curve.csv'} and figures/")
    return 0


def _jaw_ratio(text: str) -> float | None:
    """--jaw-ratio: a number, or 'flat' (None: flat platens)."""
    if text == "flat":
        return None
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"the jaws' radius over the disk's (e.g. 1.5), or flat, got {text!r}") from None


def _lab_brazilian(args) -> int:
    from ..lab import brazilian
    from ..lab_loading import platen_keyword

    out = result_folder(args.out, overwrite=args.overwrite)
    result = brazilian(args.rock, diameter=args.diameter, seed=args.seed, jaw_ratio=args.jaw_ratio,
                       **platen_keyword(args.platen_speed), progress=not args.quiet, threads=args.threads)
    save(result, out)
    print(f"tensile strength {result.tensile_strength_pa / 1e6:.3f} MPa; wrote {out / 'summary.json'}, {out / 'curve.csv'} and figures/")
    return 0


def _lab_biaxial(args) -> int:
    from ..lab import biaxial
    from ..lab_loading import platen_keyword

    confining = stresses("lab biaxial", args.confining)
    out = result_folder(args.out, overwrite=args.overwrite)
    result = biaxial(args.rock, confining, width=args.width, height=args.height, seed=args.seed,
                     **platen_keyword(args.platen_speed), progress=not args.quiet, threads=args.threads)
    s = result.summary()
    save(result, out)
    peaks = ", ".join(f"{p / 1e6:.2f}" for p in s["peak_stress_pa"])
    fit = ("no Mohr-Coulomb fit" if s["envelope_cohesion_pa"] is None else
           f"envelope c {s['envelope_cohesion_pa'] / 1e6:.2f} MPa, phi {s['friction_angle_deg']:.1f} deg")
    print(f"peaks {peaks} MPa; {fit}; wrote {out / 'summary.json'}, the curves and figures/")
    return 0


def _calibrate(args) -> int:
    from ..calibrate import Targets, calibrate

    try:
        targets = Targets.from_toml(args.targets)
    except (OSError, ValueError) as e:
        raise SystemExit(f"smsdem calibrate: --targets: {e}") from None
    confining = stresses("calibrate", args.confining)
    if args.specimens < 1:
        raise SystemExit(f"smsdem calibrate: --specimens: at least 1, got {args.specimens}")
    if args.disks is not None and args.disks < 1:
        raise SystemExit(f"smsdem calibrate: --disks: at least 1, got {args.disks}")
    workers = workers_option(args, "calibrate")
    if args.threads is not None and (args.scheduler or workers != 1):
        raise SystemExit("smsdem calibrate: --threads: the lab tests run here on threads only without --workers or "
                         "--scheduler, whose processes take a test each")
    out = result_folder(args.out, overwrite=args.overwrite)
    # --threads: a pool of that many threads here, at most that many tests at once (one a core without it).
    here = cf.ThreadPoolExecutor(args.threads) if args.threads is not None else contextlib.nullcontext()
    with executor_for("calibrate", args.scheduler, workers) as pool, here as threads:
        executor = threads or pool
        result = calibrate(args.start, targets, trials=args.trials, tolerance=args.tolerance, seed=args.seed,
                           specimens=args.specimens, disks=args.disks, confining=confining, width=args.width,
                           height=args.height, diameter=args.diameter, record=out / "trials.jsonl", name=args.name,
                           progress=not args.quiet, executor=executor)
    result.rock.save(out / "rock.json")
    _write_json(out / "summary.json", {**result.summary(), "rock_file": "rock.json"})
    print(f"{result.message}; wrote {out / 'summary.json'}, {out / 'trials.jsonl'} and the best rock as "
          f"{out / 'rock.json'} (--rock {out / 'rock.json'})")
    if args.specimens == 1 and not args.quiet:
        # One packing's strength can be a quarter off another's: met on one, a target may be missed on the next.
        sizes = f"--width {args.width * 1e3:g}mm --height {args.height * 1e3:g}mm"
        print(f"note: each trial measured one packing (--specimens 1); check the rock on others (smsdem lab ucs --rock "
              f"{out / 'rock.json'} {sizes} --seed 7, or smsdem.calibrate.lab_values), or calibrate with --specimens 3")
    return 0 if result.message == "all targets met" else 3


def add_calibrate(commands) -> None:
    cal = commands.add_parser("calibrate", help="search micro parameters that meet lab targets (UCS, tensile, E, c, phi)",
                              epilog="Exit status 0 when the best trial meets every target within --tolerance, 3 when it "
                                     "misses one (its rock is written all the same).")
    cal.add_argument("--targets", required=True, help="TOML file with ucs_pa, tensile_strength_pa, young_modulus_pa "
                                                      "and optionally cohesion_pa, friction_angle_deg")
    cal.add_argument("--out", default="runs/calibrate",
                     help="folder for summary.json, trials.jsonl (one line a trial) and rock.json (the best rock, for "
                          "--rock; default runs/calibrate)")
    cal.add_argument("--start", type=rock_argument, default="paper-black",
                     help="the rock whose parameters the search starts from: a preset or a rock file (default "
                          "paper-black: Table 3 as printed); the search moves its moduli and bond strengths (and bond "
                          "friction angle, for a friction-angle target), and keeps the rest (density, grain sizes, porosity, soft share): give one with the rock's density")
    cal.add_argument("--name", help="the calibrated rock's name (default the start's, with ', calibrated')")
    cal.add_argument("--width", type=si_value("m"), default=0.025, help="the UCS and biaxial specimens' width, m or e.g. 25mm (default 25 mm)")
    cal.add_argument("--height", type=si_value("m"), default=0.05, help="their height (default 50 mm)")
    cal.add_argument("--diameter", type=si_value("m"), default=0.025, help="the Brazilian disks' diameter (default 25 mm)")
    cal.add_argument("--trials", type=int, default=20, help="most trials to run (default 20)")
    cal.add_argument("--tolerance", type=float, default=0.05, help="relative error accepted on every target (default 0.05)")
    cal.add_argument("--seed", type=int, default=0, help="packing seed (of the first specimen; default 0)")
    cal.add_argument("--specimens", type=int, default=1,
                     help="packings (seeds seed, seed + 1, ...) each trial averages over, as a lab does (default 1; "
                          "one packing's strength can be a quarter off another's: 3 for a rock to use)")
    cal.add_argument("--disks", type=int, default=None,
                     help="Brazilian disks (seeds seed, seed + 1, ...) each trial averages over (default 4 per specimen: "
                          "one disk's tensile strength scatters by about 40 %%)")
    cal.add_argument("--confining", default="2e6,10e6",
                     help="biaxial confining stresses for a cohesion or friction-angle target, Pa, comma-separated (default 2 and 10 MPa)")
    cal.add_argument("--quiet", action="store_true", help="no line per trial")
    cal.add_argument("--threads", type=thread_count,
                     help="a trial's lab tests run here at most this many at once (default one a core)")
    add_overwrite(cal)
    add_workers(cal, "each trial's lab tests side by side", told="1: here, on a thread a core")
    cal.set_defaults(run=_calibrate)


def _common(parser, test: str) -> None:
    parser.add_argument("--rock", type=rock_argument, default="black",
                        help="black, white: calibrated to the paper's Table 2 (UCS, tensile strength, E, c, phi); "
                             "paper-black, paper-white: Table 3 as printed; or a rock file (.json as smsdem calibrate "
                             "writes it, or .toml)")
    parser.add_argument("--out", default=f"runs/{test}",
                        help=f"folder for summary.json, the curves (CSV) and figures/ (default runs/{test})")
    parser.add_argument("--seed", type=int, default=0, help="packing seed (default 0)")
    parser.add_argument("--platen-speed", type=si_value("m/s"),
                        help="closing speed of the platens, m/s or e.g. 25mm/s (default: the test's own, 0.025 for ucs and brazilian, "
                             "0.05 for biaxial)")
    parser.add_argument("--quiet", action="store_true", help="no progress line")
    add_threads(parser, "a specimen")
    add_overwrite(parser)


def add_lab(commands) -> None:
    lab = commands.add_parser("lab", help="virtual lab tests on a bonded specimen")
    tests = lab.add_subparsers(title="tests", metavar="TEST", required=True, dest="test")
    ucs = tests.add_parser("ucs", help="uniaxial compression between rigid platens: UCS, E, nu")
    _common(ucs, "ucs")
    ucs.add_argument("--width", type=si_value("m"), default=0.025, help="specimen width, m or e.g. 25mm (default: the paper's 0.025)")
    ucs.add_argument("--height", type=si_value("m"), default=0.05, help="specimen height, m or e.g. 50mm (default: the paper's 0.05)")
    ucs.set_defaults(run=_lab_ucs)
    bi = tests.add_parser("biaxial", help="biaxial compression with servo-controlled confinement: peaks, phi, the envelope's c")
    _common(bi, "biaxial")
    bi.add_argument("--confining", default="2e6,5e6,8e6,10e6", help="confining stresses, Pa or e.g. 2MPa, comma-separated (default 2, 5, 8 and 10 MPa)")
    bi.add_argument("--width", type=si_value("m"), default=0.025, help="specimen width, m or e.g. 25mm (default: the paper's 0.025)")
    bi.add_argument("--height", type=si_value("m"), default=0.05, help="specimen height, m or e.g. 50mm (default: the paper's 0.05)")
    bi.set_defaults(run=_lab_biaxial)
    split = tests.add_parser("brazilian", help="Brazilian disk between the ISRM's curved jaws: tensile strength 2F/(pi D t)")
    _common(split, "brazilian")
    split.add_argument("--diameter", type=si_value("m"), default=0.025, help="disk diameter, m or e.g. 25mm (default: the paper's 0.025)")
    split.add_argument("--jaw-ratio", type=_jaw_ratio, default=1.5,
                       help="radius of the curved jaws over the disk's (default: the ISRM's 1.5), or 'flat' for flat platens")
    split.set_defaults(run=_lab_brazilian)
