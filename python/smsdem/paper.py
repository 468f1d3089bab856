"""`smsdem paper`: the paper's study (black and white samples at 0, 10, 20, 30 MPa) at a chosen
scale, and a markdown report of the trends it plots (Figs. 14, 16, 19) beside its numbers and
rock-cutting theory. Runs already in the output folder are reused, so an interrupted study resumes."""

from __future__ import annotations

import json
import math
import platform
import time
from pathlib import Path

import numpy as np

from . import __version__, plot, theory, trends
from . import _validate as check
from .case import PAPER_DEPTH, Case
from .materials import BLACK, TABLE_2
from .result import Result
from .sweep_rows import theory_columns
from .sweeps import sweep

PRESSURES_MPA = (0, 10, 20, 30)
ROCK_NAMES = ("black", "white")

#: What the paper reports (physics.md section 6): black mean peak forces (kN/m) at 0-30 MPa, the
#: linear fits of mean peak force against pressure, and the black mean-force rise over 0 MPa.
PAPER_BLACK_PEAKS_KN = (57.6, 76.0, 85.2, 102.0)
PAPER_FITS = {"black": (1.43, 58.7), "white": (0.72, 62.99)}
PAPER_BLACK_MEAN_RISE = (0.0, 0.308, 0.552, 0.978)


def run_study(scale: float, out, *, seeds=(1,), threads: int | None = None, progress: bool = True,
              backend: str = "auto", executor=None, workers: int | None = 1) -> list[dict]:
    """Run (or reuse) the eight cases for each packing seed in `seeds` under `out`/<rock>-<P>MPa
    (with -seed<N> appended when there are several seeds) and return one summary row each. They run
    as a sweep (smsdem.sweep): on `executor` (a Dask client, say) or `workers` local processes, 1
    meaning here, one after another, None as many as there are cores (`smsdem paper`'s default). A
    run found interrupted is resumed; Ctrl-C stops the study (KeyboardInterrupt) with the run in
    progress saved, so running it again goes on where it stopped."""
    out = Path(out)
    seeds = check_seeds(seeds)
    scale = _scale(scale)
    cases = {_folder(rock, p, seed, len(seeds) > 1): Case(rock=rock, pressure=p * 1e6, scale=scale, seed=seed, threads=threads,
                                                          backend=backend)
             for seed in seeds for rock in ROCK_NAMES for p in PRESSURES_MPA}
    done = sweep(cases, out, executor=executor, workers=workers, progress=progress, figures=False)  # the report draws its own
    if done.failed:
        raise RuntimeError(f"cases {', '.join(done.failed)} failed (their folders hold failed.json); "
                           "run the study again to retry them")
    rows = []
    for name, case in cases.items():
        # Summarised again from the saved arrays, so a reused run is analysed as a new one would be.
        s = Result.load(out / name).summary()
        rows.append({"rock": case.rock, "ambient_pressure_pa": case.pressure, "seed": case.seed, "folder": name, **s,
                     **theory_columns(s)})
    return rows


def _scale(scale) -> float:
    return check.in_range("scale", scale, 0.0, 1.0, "-", lo_open=True, hi_open=False)


def check_seeds(seeds) -> list[int]:
    """`seeds` as a list, refused unless they are different whole numbers >= 0."""
    seeds = list(seeds)
    if not seeds or len(set(seeds)) != len(seeds) or any(isinstance(s, bool) or not isinstance(s, int) or s < 0 for s in seeds):
        raise ValueError(f"seeds: one or more different whole numbers >= 0, got {seeds!r}")
    return seeds


def _folder(rock: str, pressure_mpa: int, seed: int, several: bool) -> str:
    return f"{rock}-{pressure_mpa}MPa" + (f"-seed{seed}" if several else "")


def _fit(rows, rock, key):
    x = np.array([r["ambient_pressure_pa"] / 1e6 for r in rows if r["rock"] == rock])
    y = np.array([np.nan if r[key] is None else r[key] / 1e3 for r in rows if r["rock"] == rock])
    return plot.fit_line(x, y)


def _rises(values) -> bool:
    v = np.array([np.nan if x is None else x for x in values], dtype=float)
    return bool(np.all(np.isfinite(v)) and np.all(np.diff(v) > 0))


def _checks(mine) -> dict:
    """The paper's trends, each True or False, for one rock's rows in order of pressure."""
    return {
        "mean force rises with pressure": _rises([r["mean_force_n_per_m"] for r in mine]),
        "mean peak force rises with pressure": _rises([r["mean_peak_force_n_per_m"] for r in mine]),
        "specific energy rises with pressure": _rises([r["specific_energy_j_per_m3"] for r in mine]),
        "chips finer at 30 MPa than at 0 MPa (area-weighted median chip, d50)": (
            mine[0]["fragment_area_d50_m2"] is not None and mine[-1]["fragment_area_d50_m2"] is not None
            and mine[-1]["fragment_area_d50_m2"] < mine[0]["fragment_area_d50_m2"]),
    }


def _verdicts(means, rows) -> list[str]:
    """Each trend in the means over seeds, and in how many seeds it holds on its own."""
    lines = []
    seeds = sorted({r.get("seed") for r in rows}, key=str)
    for rock in ROCK_NAMES:
        overall = _checks([r for r in means if r["rock"] == rock])
        each = [_checks([r for r in rows if r["rock"] == rock and r.get("seed") == s]) for s in seeds]
        for what, ok in overall.items():
            held = f" (alone in {sum(c[what] for c in each)} of {len(seeds)} seeds)" if len(seeds) > 1 else ""
            lines.append(f"- {rock}: {what}: **{'yes' if ok else 'no'}**{held}")
    return lines


def _spread(means) -> list[str]:
    """Mean +- sample standard deviation over seeds of the forces and SE, per rock and pressure."""
    lines = ["| rock | MPa | mean force kN/m | mean peak kN/m | SE MJ/m^3 | chip d50 mm^2 |", "|---|---|---|---|---|---|"]
    for r in means:
        cells = [r["rock"], f"{r['ambient_pressure_pa'] / 1e6:g}"]
        for key, scale, fmt in (("mean_force_n_per_m", 1e-3, ".2f"), ("mean_peak_force_n_per_m", 1e-3, ".2f"),
                                ("specific_energy_j_per_m3", 1e-6, ".3g"), ("fragment_area_d50_m2", 1e6, ".3g")):
            cells.append(f"{_number(r[key], scale, fmt)} +- {_number(r[key + '_std'], scale, fmt)}")
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _number(v, scale: float = 1.0, fmt: str = ".2f") -> str:
    """`v` times `scale` formatted, or "-" for a missing value; a fixed-point value too small for
    `fmt`'s digits (4.78 N/m as 0.00 kN/m) in two significant ones."""
    if v is None:
        return "-"
    shown = format(v * scale, fmt)
    return format(v * scale, ".2g") if fmt.endswith("f") and v != 0 and float(shown) == 0 else shown


def _table(rows, scale) -> list[str]:
    head = ("| rock | MPa | mean force kN/m | mean peak kN/m | mean peak / scale kN/m | paper mean peak kN/m | "
            "SE MJ/m^3 | tensile | shear | T/S | chips | of one grain | chip d50 mm^2 |")
    lines = [head, "|" + "---|" * (head.count("|") - 1)]
    for r in rows:
        p = r["ambient_pressure_pa"] / 1e6
        a, b = PAPER_FITS[r["rock"]]
        paper = (f"{PAPER_BLACK_PEAKS_KN[PRESSURES_MPA.index(int(p))]:.1f}" if r["rock"] == "black"
                 else f"{a * p + b:.1f} (fit)")
        cells = [
            r["rock"], f"{p:g}", _number(r["mean_force_n_per_m"], 1e-3), _number(r["mean_peak_force_n_per_m"], 1e-3),
            _number(r["mean_peak_force_n_per_m"], 1e-3 / scale, ".1f"), paper,
            _number(r["specific_energy_j_per_m3"], 1e-6, ".3g"), _number(r["cracks_tensile"], fmt=".0f"),
            _number(r["cracks_shear"], fmt=".0f"), _number(r["tensile_shear_ratio"]), _number(r["fragments"], fmt=".0f"),
            _number(r["fragments_of_one_grain"], fmt=".0f"),
            _number(r["fragment_area_d50_m2"], 1e6, ".3g"),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return lines


def _startup(runs) -> str:
    """How many of the study's `runs` (one summary row each) the tool's first touch cracked more than
    halfway down before the cut engaged, and the share of all cracks that formed before then."""
    through = sum(map(trends.broken_by_first_touch, runs))
    cracks = sum(r["cracks_tensile"] + r["cracks_shear"] for r in runs)
    share = sum(r["cracks_before_engagement"] for r in runs) / cracks if cracks else 0.0
    told = (f"- The tool's first touch: in {through} of {len(runs)} runs its cracks reached more than halfway down "
            f"the block before the cut engaged, and {share:.0%} of all the cracks formed before then.")
    if not through:
        return told
    return (told + " There the intact rock held the tip's one grain at many times what cutting theory gives, then "
            "cracked through towards the fixed base, and the cut that followed was of the broken block: the crack "
            "counts, chips and SE include that damage, and the trends compare blocks broken at the start "
            "(benchmarks/RESULTS.md, \"The first touch cracks the block\").")


def _damping(runs) -> str:
    """The local damping the study's `runs` (one summary row each) ran at, the share of the tool's
    work it took at 0 MPa, and what it does to the pressure effect."""
    dampings = sorted({r["case"].get("damping") for r in runs} - {None})
    at_zero = [r["tool_work_shares"]["damping"] for r in runs if r["ambient_pressure_pa"] == 0 and r.get("tool_work_shares")]
    ran = f"{', '.join(f'{d:g}' for d in dampings)} in these runs" if dampings else "not recorded in these runs"
    took = f"; it took {sum(at_zero) / len(at_zero):.0%} of the tool's work at 0 MPa" if at_zero else ""
    return (f"- The local damping: {ran} (the cut's default 0.1, physics.md's; the paper gives none, PFC's default is "
            f"0.7){took}. It moves the pressure effect: on the paper's block the effect falls as the damping rises, and "
            "at the damping that meets the paper's 0 MPa force (0.4) it is still about three times the paper's "
            "(benchmarks/RESULTS.md, \"What the local damping takes\"; `smsdem cut --damping`).")


def _disagreements(rows, scale, seeds, runs) -> list[str]:
    """Where this model departs from the paper, with the numbers of this study (`rows` the means
    over seeds, `runs` every run) and the reasons known."""
    by = {(r["rock"], round(r["ambient_pressure_pa"] / 1e6)): r for r in rows}
    lines = [_startup(runs), _damping(runs)]
    for rock in ROCK_NAMES:
        a, b = PAPER_FITS[rock]
        paper_rise = (a * 30 + b) / b
        p0, p30 = by[(rock, 0)]["mean_peak_force_n_per_m"], by[(rock, 30)]["mean_peak_force_n_per_m"]
        if p0 and p30:
            lines.append(f"- {rock}: the mean peak force grows {p30 / p0:.1f} times from 0 to 30 MPa; the paper's fit "
                         f"y = {a} x + {b} grows {paper_rise:.2f} times.")
    lines += [
        "- Why the pressure matters so much more here: at 0 MPa the suction a dilating cut zone can draw is capped "
        "by cavitation at about 0.1 MPa, while by 2 MPa the cap holds under 1 % of the cut zone and from 10 MPa "
        "none, its suction reaching half the ambient pressure and more (benchmarks/RESULTS.md, \"Between 0 and 10 "
        "MPa\"; at 0 MPa with water that never cavitates the paper's block cuts at 1.55 times its 30 MPa force, so "
        "the pressure acts through the room it leaves the suction; the free-surface rule does not see a crack "
        "inside the rock, which stays undrained: with the cracks that reach the sea drained (crack_drainage) "
        "the paper's block has no pressure effect left, its 10 and 30 MPa cuts 0.85 and 0.81 times its 0 MPa "
        "cut's mean force, so the paper's rise lies between the two rules, \"Cracks open to the sea, in the "
        "solver\"); with k = 1e-15 "
        "m^2 the pore pressure cannot diffuse across a kernel length (about 1 ms) while the tool passes, so the "
        "cut zone stays undrained and the suction confines it (dilatancy hardening, as rock-cutting tests on "
        "impermeable rock under pressure show). Unlike the paper, free-surface particles here feel the "
        "pore-pressure gradient too, so the water's confinement reaches the cut surface; with the paper's rule "
        "every new crack face spalled under suction and the fluid did tens of times the tool's work; and the "
        "gradient is the symmetric form of the excess over the ambient pressure, whose forces are pairwise equal "
        "and opposite, where the difference form (p_j - p_i) flung single grains near crack faces at up to km/s.",
        "- Shear cracks: the black preset's bond cohesion is "
        f"{BLACK.bond.cohesion / BLACK.bond.tensile_strength:.1f} times its tensile strength, with a bond friction "
        f"angle of {BLACK.bond.friction_angle:.1f} deg; the calibration set both to meet Table 2's friction angle "
        "(benchmarks/RESULTS.md), not the paper's crack counts, so its tensile/shear ratio is not comparable with "
        "the paper's.",
        "- The white sample is the WHITE preset, calibrated to Table 2's white values as the black one is; the "
        "paper's own Table 3 gives far weaker rock in this model (benchmarks/RESULTS.md).",
        f"- Scale {scale:g}: the cut is {15 * scale:g} mm deep, {15 * scale / 1.25:.1f} mean grain diameters, so chips "
        f"hold a few grains and one packing decides much ({_seed_words(seeds)}); the paper's trends are for 15 mm.",
    ]
    return lines


def _theory(scale, rows, reference=None) -> list[str]:
    psi = math.degrees(math.atan(0.5))
    depth = PAPER_DEPTH * scale
    t2 = TABLE_2["black"]
    own = BLACK.macro
    lines = ["| formula | c, phi or sigma_t from | tool friction | at 15 mm kN/m | at this depth kN/m |", "|---|---|---|---|---|"]
    for label, c, phi in (("Table 2", t2["cohesion_pa"], t2["friction_angle_deg"]),
                          ("the BLACK preset's lab tests", own["cohesion_pa"], own["friction_angle_deg"])):
        for fr, name in ((0.0, "none"), (psi, "mu = 0.5")):
            full, here = (theory.nishimatsu(c, phi, d, 15.0, fr) / 1e3 for d in (PAPER_DEPTH, depth))
            lines.append(f"| Nishimatsu | {label} (c {c / 1e6:.2f} MPa, phi {phi:.1f} deg) | {name} | {full:.1f} | {here:.2f} |")
    for label, tensile in (("Table 2", t2["tensile_strength_pa"]), ("the BLACK preset's lab tests", own["tensile_strength_pa"])):
        for fr, name in ((0.0, "none"), (psi, "mu = 0.5")):
            full, here = (theory.evans(tensile, d, 15.0, fr) / 1e3 for d in (PAPER_DEPTH, depth))
            lines.append(f"| Evans | {label} (sigma_t {tensile / 1e6:.2f} MPa) | {name} | {full:.1f} | {here:.2f} |")
    black0 = next(r for r in rows if r["rock"] == "black" and r["ambient_pressure_pa"] == 0)
    lines += ["", "The force figure's dotted (Nishimatsu) and dash-dotted (Evans) lines are each preset's own: its lab "
                  "tests' values, the tool's mu = 0.5, this depth.", "",
              _in_band(black0, depth, f"this study (scale {scale:g})")]
    if reference is not None:
        ref = json.loads((Path(reference) / "summary.json").read_text())
        lines.append(_in_band(ref, ref["case"]["depth_m"], f"the full-geometry run in {reference} "
                                                           f"({ref['cut_distance_m'] * 1e3:.0f} mm of cut)"))
    return lines


def _in_band(summary: dict, depth: float, what: str) -> str:
    """Whether a 0 MPa black run's mean peak force lies between Nishimatsu's and Evans's forces
    (frictionless, Table 2 strengths) at its cutting depth `depth` (m)."""
    t2 = TABLE_2["black"]
    low = theory.nishimatsu(t2["cohesion_pa"], t2["friction_angle_deg"], depth, 15.0, 0.0)
    high = theory.evans(t2["tensile_strength_pa"], depth, 15.0, 0.0)
    peak = summary["mean_peak_force_n_per_m"]
    if peak is None:
        return f"- {what}: no force peaks at 0 MPa, nothing to compare."
    inside = "inside" if low <= peak <= high else "outside"
    return (f"- {what}: black at 0 MPa, mean peak {peak / 1e3:.2f} kN/m at {depth * 1e3:g} mm depth: {inside} "
            f"the band from Nishimatsu ({low / 1e3:.2f} kN/m) to Evans ({high / 1e3:.2f} kN/m), both frictionless "
            f"with Table 2's strengths.")


def _seed_words(seeds) -> str:
    return f"seed {seeds[0]}" if len(seeds) == 1 else f"the mean over seeds {', '.join(map(str, seeds))}"


def write_report(rows, scale, out, wall_time: float, reference=None) -> Path:
    """report.md with the trend figures, the table beside the paper, the verdicts and the theory;
    with several packing seeds, of the means over them, and their spread."""
    out = Path(out)
    seeds = sorted({r.get("seed", 1) for r in rows})
    means = trends.mean_rows(rows)
    figures = trends.draw(means, out / "figures")
    fits = []
    for rock in ROCK_NAMES:
        for key, what in (("mean_force_n_per_m", "mean force"), ("mean_peak_force_n_per_m", "mean peak force")):
            a, b = _fit(means, rock, key)
            fits.append(f"- {rock} {what}: y = {a:.2f} x + {b:.2f} (kN/m, x in MPa)")
        pa, pb = PAPER_FITS[rock]
        fits.append(f"- {rock} mean peak force, paper (full scale): y = {pa:.2f} x + {pb:.2f}; "
                    f"scaled by {scale:g}: y = {pa * scale:.2f} x + {pb * scale:.2f}")
    text = [
        f"# smsdem paper study at scale {scale:g}",
        "",
        f"smsdem {__version__}, {platform.node()} ({platform.processor() or platform.machine()}), "
        f"{time.strftime('%Y-%m-%d')}; wall time {wall_time / 60:.1f} min for the runs made now.",
        f"Block {300 * scale:g} x {120 * scale:g} mm, cutting depth {15 * scale:g} mm, wedge tip 60 deg at 45 deg "
        f"(rake 15 deg), 1 m/s, {_seed_words(seeds)}. Rocks: smsdem's presets BLACK and WHITE, calibrated in this "
        "model to the paper's Table 2.",
        "The paper is Dai, Li & Li (2022), J. Mar. Sci. Eng. 10(9) 1306. Its numbers here are the black sample's mean "
        "peak forces and both samples' line fits of mean peak force against pressure, from its text on Fig. 16; its "
        "white mean peak forces are not printed, so the white rows give its line fit's value, marked (fit).",
        "Forces scale with the cutting depth in cutting theory, so the column 'mean peak / scale' sets a reduced "
        "run beside the paper's full-scale numbers.",
        "",
        "## Results beside the paper", "", *_table(means, scale), "",
        *(["## Spread over packing seeds (mean +- sample standard deviation)", "", *_spread(means), ""] if len(seeds) > 1 else []),
        "## Linear fits of force against ambient pressure", "", *fits, "",
        "## The paper's trends, as this model reproduces them (nothing tuned)", "", *_verdicts(means, rows), "",
        "## Where the model disagrees with the paper, and why", "", *_disagreements(means, scale, seeds, rows), "",
        "## Rock-cutting theory", "", *_theory(scale, means, reference), "",
        "## Figures", "", *[f"![{p.stem}](figures/{p.name})" for p in figures], "",
        *[f"- [{r['rock']} at {r['ambient_pressure_pa'] / 1e6:g} MPa{'' if len(seeds) == 1 else ', seed ' + str(r['seed'])}]"
          f"({r['folder']}/figures/force_history.png)" for r in rows],
        "",
    ]
    path = out / "report.md"
    path.write_text("\n".join(text))
    return path


def study(scale: float, out, *, seeds=(1,), threads: int | None = None, progress: bool = True,
          reference=None, backend: str = "auto", executor=None, workers: int | None = 1) -> Path:
    """Run the study and write its report; returns the report's path. `reference` is the folder of
    a full-geometry black run at 0 MPa (benchmarks/cutting.py) to set beside cutting theory;
    `seeds` the packing seeds (several give the report's means and spread); `backend` is where the
    pore-pressure passes run ("auto", "cpu", "gpu"); `executor` and `workers` where the cases run
    (see run_study)."""
    begun, scale = time.perf_counter(), _scale(scale)
    rows = run_study(scale, out, seeds=seeds, threads=threads, progress=progress, backend=backend, executor=executor,
                     workers=workers)
    return write_report(rows, scale, out, time.perf_counter() - begun, reference)
