"""What the tool's first touch of intact rock does (benchmarks/RESULTS.md, "The first touch cracks
the block"): dry cuts of a rectangular block, each stopped 2 mm after the tool first touches it,
varying one thing at a time from the reduced case `smsdem cut` runs (BLACK, 60 x 24 mm, 3 mm deep,
1 m/s, tool friction 0.5, local damping 0.1, packing seed 1). For each: the largest Fx in those
2 mm, how many bonds broke, and how far from the cut the deepest and the furthest crack lie.

    python benchmarks/first_touch.py [--out benchmarks/first-touch.json] [--only NAME ...]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
import warnings

import numpy as np

import smsdem as sd
from smsdem.materials import ROCKS

BASE = {"rock": "black", "width": 0.06, "height": 0.024, "depth": 0.003, "speed": 1.0, "friction": 0.5,
        "damping": None, "seed": 1}
#: Each variant: its name and what it changes in BASE (m, m/s, dimensionless).
VARIANTS = {
    "reduced block (smsdem cut's)": {},
    "a tenth of the speed": {"speed": 0.1},
    "lab damping 0.7": {"damping": 0.7},
    "frictionless tool": {"friction": 0.0},
    "packing seed 2": {"seed": 2},
    "WHITE": {"rock": "white"},
    "PAPER_BLACK (Table 3 as printed)": {"rock": "paper-black"},
    "block 150 x 60 mm": {"width": 0.15, "height": 0.06},
    "block 150 x 60 mm, 7.5 mm deep (scale 0.5)": {"width": 0.15, "height": 0.06, "depth": 0.0075},
    "the paper's block, 300 x 120 mm, 15 mm deep": {"width": 0.3, "height": 0.12, "depth": 0.015},
}
AFTER_TOUCH = 2e-3  # m of the tool's advance after it first touches the block


def first_touch(rock, width, height, depth, speed, friction, damping, seed) -> dict:
    block = sd.Specimen.rectangle(width, height, ROCKS[rock], seed=seed)
    cutter = sd.Cutter.wedge(depth=depth, speed=speed, friction=friction)
    sim = sd.Simulation(block, cutter, fluid=None, damping=damping)
    # The tip starts one largest radius clear of the block's left edge; grains stand out of it by
    # up to that much, so the touch comes within two radii of advance.
    begun = time.perf_counter()
    r = sim.run(distance=2 * block.rock.r_max + AFTER_TOUCH)
    wall = time.perf_counter() - begun
    fx = r.tool_force[:, 0]
    touch = float(r.distance[np.argmax(fx > 0)])
    window = (r.distance >= touch) & (r.distance < touch + AFTER_TOUCH)
    at = r.crack_distance
    early = (at >= touch) & (at < touch + AFTER_TOUCH)
    surface = float((block.positions[:, 1] + block.radii).max())
    x, y = r.cracks["x"][early], r.cracks["y"][early]
    return {
        "particles": len(block), "bonds": int(len(block.bond_pairs)), "touch_m": touch,
        "max_fx_n_per_m": float(fx[window].max()),
        "at_advance_after_touch_m": float(r.distance[window][fx[window].argmax()] - touch),
        "cracks": int(early.sum()), "shear_cracks": int((r.cracks["mode"][early] == "shear").sum()),
        "deepest_below_surface_m": float(surface - y.min()) if len(y) else None,
        "furthest_from_left_edge_m": float(x.max()) if len(x) else None,
        "wall_s": wall,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="benchmarks/first-touch.json")
    ap.add_argument("--only", nargs="+", choices=list(VARIANTS), help="run only these variants")
    args = ap.parse_args()
    # Each run would warn of what this script measures and prints.
    warnings.filterwarnings("ignore", message="the tool's first touch")
    rows = []
    for name in args.only or VARIANTS:
        case = {**BASE, **VARIANTS[name]}
        row = {"variant": name, **case, **first_touch(**case)}
        rows.append(row)
        deepest = row["deepest_below_surface_m"] or 0.0
        print(f"{name}: max Fx {row['max_fx_n_per_m'] / 1e3:.1f} kN/m at +{row['at_advance_after_touch_m'] * 1e3:.2f} mm, "
              f"{row['cracks']} cracks ({row['shear_cracks']} shear) of {row['bonds']} bonds, the deepest "
              f"{deepest * 1e3:.1f} mm down the {case['height'] * 1e3:.0f} mm block", flush=True)
    record = {"command": "python benchmarks/first_touch.py", "machine": f"{platform.node()}, {platform.machine()}",
              "smsdem": sd.__version__, "after_touch_m": AFTER_TOUCH, "rows": rows}
    with open(args.out, "w") as f:
        json.dump(record, f, indent=2)


if __name__ == "__main__":
    main()
