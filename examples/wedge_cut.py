"""A wedge cutting a small bonded block: the DEM core end to end.

A specimen of the paper's black sample (its Table 3 micro parameters, radii 0.5-0.75 mm, 40 % soft
particles) has its right and bottom edges fixed; a 60-degree wedge with a
15-degree rake face moves into it at 1 m/s. Prints the cutting force (paper's sign: Fx > 0 opposes
the tool's advance), the crack counts by mode and the energy ledger; writes the force history as CSV.

    python examples/wedge_cut.py                 # 60 x 24 mm block, 3 mm deep, 10 mm of cut
    python examples/wedge_cut.py --smoke         # a short cut for CI, asserting physical bounds

This is the DEM core alone (no pore pressure); `smsdem cut` will run the paper's coupled case.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import smsdem as sd

ROCK = sd.PAPER_BLACK


def cut(width, height, depth, distance, speed=1.0, seed=1, progress=True):
    block = sd.Specimen.rectangle(width, height, ROCK, seed=seed)
    x = block.positions
    sim = block.simulation(fixed=(x[:, 0] > width - 2 * ROCK.r_max) | (x[:, 1] < 2 * ROCK.r_max), damping=0.1,
                           record_interval=100)
    start_balance = sim.energy["balance"]
    # Let the stress locked in by the packing settle under bonds before the tool arrives.
    sim.run(2e-4)
    top = x[:, 1].max() + ROCK.r_max
    cutter = sd.tools.wedge_polygon([-ROCK.r_max, top - depth], length=2 * depth + 0.005)
    tool = sim.add_wall(cutter, velocity=(speed, 0.0), friction=0.5)
    sim.run(distance / speed, progress=progress)
    return sim, tool, start_balance


def summarise(sim, tool, start_balance):
    h = tool.history
    fx, fy = 0.0 - h["fx"], 0.0 - h["fy"]  # paper's convention: forces on the tool, Fx > 0 resists the advance
    engaged = fx > 0.05 * fx.max() if len(fx) and fx.max() > 0 else np.zeros(len(fx), bool)
    modes = sim.cracks["mode"]
    e = sim.energy
    return {
        "particles": len(sim),
        "bonds": int(len(sim.bonds)),
        "steps": sim.steps,
        "cut_distance_m": float(tool.displacement[0]),
        "mean_force_n_per_m": float(fx[engaged].mean()) if engaged.any() else 0.0,
        "peak_force_n_per_m": float(fx.max()) if len(fx) else 0.0,
        "mean_normal_force_n_per_m": float(fy[engaged].mean()) if engaged.any() else 0.0,
        "cracks_tensile": int((modes == "tensile").sum()),
        "cracks_shear": int((modes == "shear").sum()),
        "energy_j_per_m": e,
        "energy_balance_drift_j_per_m": e["balance"] - start_balance,
    }


def main():
    ap = argparse.ArgumentParser(description="A wedge cutting a small bonded block (DEM core only).")
    ap.add_argument("--smoke", action="store_true", help="a short cut for CI that asserts physical bounds")
    ap.add_argument("--out", default="runs/wedge_cut", help="folder for summary.json and forces.csv")
    args = ap.parse_args()
    if args.smoke:
        run = cut(width=0.03, height=0.012, depth=0.003, distance=0.002, progress=False)
    else:
        run = cut(width=0.06, height=0.024, depth=0.003, distance=0.01)
    s = summarise(*run)
    sim, tool, _ = run
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    h = tool.history
    np.savetxt(out / "forces.csv", np.column_stack([h["time"], h["dx"], 0.0 - h["fx"], 0.0 - h["fy"]]), delimiter=",",
               header="time_s,distance_m,fx_n_per_m,fy_n_per_m", comments="")
    (out / "summary.json").write_text(json.dumps(s, indent=2))
    print(f"{s['particles']} particles, {s['bonds']} bonds, {s['steps']} steps, cut {s['cut_distance_m'] * 1e3:.1f} mm")
    print(f"mean cutting force {s['mean_force_n_per_m'] / 1e3:.2f} kN/m, peak {s['peak_force_n_per_m'] / 1e3:.2f} kN/m")
    print(f"cracks: {s['cracks_tensile']} tensile, {s['cracks_shear']} shear")
    print("energy (J/m): " + ", ".join(f"{k} {v:.3g}" for k, v in s["energy_j_per_m"].items()))
    print(f"wrote {out / 'summary.json'} and {out / 'forces.csv'}")
    if args.smoke:
        assert s["mean_force_n_per_m"] > 0, "the rock must resist the tool's advance"
        assert s["cracks_tensile"] + s["cracks_shear"] > 0, "cutting must break bonds"
        # Every joule the tool supplied is found stored or dissipated.
        supplied = s["energy_j_per_m"]["boundary_work"]
        assert supplied > 0 and abs(s["energy_balance_drift_j_per_m"]) < 0.01 * supplied, s["energy_j_per_m"]


if __name__ == "__main__":
    main()
