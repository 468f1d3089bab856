"""How far a cut's cracks reach (benchmarks/RESULTS.md, "The full geometry at four pressures"):
for each result folder, its forces and start-up damage, the deepest crack below the surface in
each stretch of the tool's advance,
and the cracks in a band just above the block's fixed bottom layer: how many, how they lie (a bond
whose normal is within 45 degrees of the vertical opens a horizontal crack), where along the block
and at what tool force they broke, beside the run's forces.

    python benchmarks/crack_reach.py runs/full-0MPa-v2 runs/full-30MPa-v2 ... [--band 0.1 | --band-height 0.012]
        [--stretch 0.01] [--out FILE.json]

Blocks of different heights (smsdem cut --height) are compared over the same band with
--band-height (m), and by how many cracks lie deeper than each of DEPTHS below the surface.
"""

from __future__ import annotations

import argparse
import json

import numpy as np

import smsdem as sd


#: Depths below the surface (m) that the cracks past each are counted at.
DEPTHS = (0.025, 0.05, 0.075, 0.1, 0.15, 0.2)


def crack_reach(folder: str, band: float, stretch: float, band_height: float | None = None) -> dict:
    """The reach of the cracks in the run saved in `folder`: `band` is the base band's height over
    the block's (-), or `band_height` (m) where given; `stretch` the length of advance each
    deepest crack is taken over (m)."""
    r = sd.Result.load(folder)
    height = r.case["height_m"]
    band_top = band * height if band_height is None else band_height
    # The fixed bottom layer: fixed particles of the block's left half (the right edge is fixed too).
    bottom = r.fixed & (r.initial_positions[:, 0] < 0.5 * r.case["width_m"])
    fixed_top = float((r.initial_positions[bottom, 1] + r.radii[bottom]).max())
    c = r.cracks
    inside = c["y"] < fixed_top + band_top
    # The Fx of the record each crack formed in (N/m).
    record = np.clip(np.searchsorted(r.time, c["time"][inside]), 0, len(r.time) - 1)
    fx = r.tool_force[record, 0]
    s = r.summary()
    surface = float((r.initial_positions[:, 1] + r.radii).max())
    at = r.crack_distance
    edges = stretch * np.arange(np.ceil(r.cut_distance / stretch - 1e-3) + 1)  # m, to the cut's end (a last 0.1 % of a stretch is none)
    deepest = [float((surface - c["y"][(at >= a) & (at < b)].min()) * 1e3) if ((at >= a) & (at < b)).any() else None
               for a, b in zip(edges[:-1], edges[1:])]
    return {
        "stretch_mm": stretch * 1e3,
        "deepest_crack_mm": deepest,
        "folder": folder,
        "pressure_mpa": r.case["ambient_pressure_pa"] / 1e6,
        "cracks": int(len(c)),
        "block_height_mm": height * 1e3,
        "cracks_deeper_than_mm": {f"{d * 1e3:g}": int((surface - c["y"] > d).sum()) for d in DEPTHS},
        "band_top_mm": (fixed_top + band_top) * 1e3,
        "band_cracks": int(inside.sum()),
        "band_horizontal_share": float((np.abs(c["ny"][inside]) > np.abs(c["nx"][inside])).mean()) if inside.any() else None,
        "band_x_mm": [float(c["x"][inside].min() * 1e3), float(c["x"][inside].max() * 1e3)] if inside.any() else None,
        "band_fx_median_kn_per_m": float(np.median(fx) / 1e3) if inside.any() else None,
        "band_fx_min_kn_per_m": float(fx.min() / 1e3) if inside.any() else None,
        "cut_mm": r.cut_distance * 1e3,
        "mean_force_kn_per_m": _kilo(s["mean_force_n_per_m"]),
        "mean_peak_force_kn_per_m": _kilo(s["mean_peak_force_n_per_m"]),
        "peaks": s["peaks"],
        "max_force_kn_per_m": _kilo(s["max_force_n_per_m"]),
        "startup_max_force_kn_per_m": float(r.tool_force[~r.engaged, 0].max() / 1e3),
        "specific_energy_mj_per_m3": (s["specific_energy_j_per_m3"] or float("nan")) / 1e6,
        "cracks_before_engagement": s["cracks_before_engagement"],
        "startup_crack_depth_mm": (s["startup_crack_depth_m"] or float("nan")) * 1e3,
        "chip_d50_mm2": (s["fragment_area_d50_m2"] or float("nan")) * 1e6,
    }


def _kilo(v) -> float:
    """N/m as kN/m (nan for None)."""
    return float("nan") if v is None else v / 1e3


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", help="result folders (smsdem cut --out)")
    parser.add_argument("--band", type=float, default=0.1, help="the band's height over the block's (default 0.1)")
    parser.add_argument("--band-height", type=float, help="the band's height, m, for blocks of different heights")
    parser.add_argument("--stretch", type=float, default=0.01, help="advance per deepest crack, m (default 0.01)")
    parser.add_argument("--out", help="JSON file for the rows")
    args = parser.parse_args()
    rows = [crack_reach(f, args.band, args.stretch, args.band_height) for f in args.folders]
    print("| pressure MPa | cut mm | mean Fx kN/m | mean peak kN/m (peaks) | largest Fx engaged / before kN/m | SE MJ/m^3 | "
          "cracks (before engaging) | start-up cracks deep mm | chip d50 mm^2 |")
    print("|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['pressure_mpa']:g} | {r['cut_mm']:.1f} | {r['mean_force_kn_per_m']:.2f} | {r['mean_peak_force_kn_per_m']:.2f} "
              f"({r['peaks']}) | {r['max_force_kn_per_m']:.1f} / {r['startup_max_force_kn_per_m']:.1f} | "
              f"{r['specific_energy_mj_per_m3']:.3f} | {r['cracks']} ({r['cracks_before_engagement']}) | "
              f"{r['startup_crack_depth_mm']:.1f} | {r['chip_d50_mm2']:.2f} |")
    print()
    print(f"deepest crack below the surface (mm) in each {args.stretch * 1e3:g} mm of advance:")
    for r in rows:
        print(f"| {r['pressure_mpa']:g} MPa | " + " | ".join("-" if d is None else f"{d:.0f}" for d in r["deepest_crack_mm"]) + " |")
    print()
    print("cracks deeper below the surface than (mm):")
    print("| pressure MPa | block mm | " + " | ".join(f"{d * 1e3:g}" for d in DEPTHS) + " |")
    print("|---|---|" + "---|" * len(DEPTHS))
    for r in rows:
        print(f"| {r['pressure_mpa']:g} | {r['block_height_mm']:.0f} | " + " | ".join(str(n) for n in r["cracks_deeper_than_mm"].values()) + " |")
    print()
    within = f"{args.band_height * 1e3:g} mm" if args.band_height is not None else f"{args.band:.0%} of the block's height"
    print(f"cracks within {within} above its fixed bottom layer:")
    print("| pressure MPa | cracks | horizontal | x mm | Fx at them kN/m (median, least) |")
    print("|---|---|---|---|---|")
    for r in rows:
        x = "-" if r["band_x_mm"] is None else f"{r['band_x_mm'][0]:.0f}-{r['band_x_mm'][1]:.0f}"
        share = "-" if r["band_horizontal_share"] is None else f"{r['band_horizontal_share']:.0%}"
        fx = "-" if r["band_fx_median_kn_per_m"] is None else f"{r['band_fx_median_kn_per_m']:.0f}, {r['band_fx_min_kn_per_m']:.0f}"
        print(f"| {r['pressure_mpa']:g} | {r['band_cracks']} | {share} | {x} | {fx} |")
    if args.out:
        with open(args.out, "w") as f:
            json.dump(rows, f, indent=1)


if __name__ == "__main__":
    main()
