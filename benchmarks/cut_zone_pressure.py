"""How deep the pore water's suction reaches in the cut zone of saved cuts (benchmarks/RESULTS.md,
"How deep the suction goes"): for each result folder, over its snapshots of the engaged cut, the
particles of the block (not on chips, not fixed) within one cutting depth of the tool's tip: the
share of them at the cavitation floor (or below it, for water that never cavitates:
benchmarks/no_cavitation.py), their mean excess pore pressure over the ambient one and its 10th
and 1st percentiles (the suction's size), beside the deepest suction the water may reach there,
CAVITATION_PRESSURE - ambient (None without cavitation).

    python benchmarks/cut_zone_pressure.py FOLDER ... [--out benchmarks/cut-zone-pressure.json]
"""

from __future__ import annotations

import argparse
import json
import platform
from pathlib import Path

import numpy as np

import smsdem as sd
from smsdem.pore_fluid import CAVITATION_PRESSURE

#: A particle within this of the floor is at it, Pa (the clamp sets it exactly; its neighbours' sums do not).
AT_FLOOR = 1e3


def cut_zone(folder: Path) -> dict:
    """The cut zone's pore pressure in the engaged snapshots of the cut saved in `folder`."""
    result = sd.Result.load(folder)
    case = result.case
    ambient, depth = case["ambient_pressure_pa"], case["depth_m"]
    cavitates = (case.get("fluid") or {}).get("cavitation", True)  # (a dry cut has no fluid: refused below)
    excess, at_floor = [], []
    for k, snap in enumerate(result.snapshots):
        if snap.distance < case["engage_distance_m"] or snap.pore_pressure is None:
            continue
        near = np.hypot(*(snap.positions - snap.tip).T) < depth
        block = near & ~result.on_chips(k) & ~result.fixed
        p = snap.pore_pressure[block]
        excess.append(p - ambient)
        at_floor.append(p <= CAVITATION_PRESSURE + AT_FLOOR)
    if not excess:
        raise SystemExit(f"{folder}: no snapshot of the engaged cut with pore water")
    e, f = np.concatenate(excess), np.concatenate(at_floor)
    return {"folder": str(folder), "ambient_pressure_mpa": ambient / 1e6, "damping": case.get("damping"),
            "snapshots": len(excess), "particles_sampled": int(e.size),
            "cavitation": cavitates,
            "deepest_possible_suction_mpa": (CAVITATION_PRESSURE - ambient) / 1e6 if cavitates else None,
            "share_at_floor": float(f.mean()), "mean_excess_mpa": float(e.mean() / 1e6),
            "p10_excess_mpa": float(np.percentile(e, 10) / 1e6), "p1_excess_mpa": float(np.percentile(e, 1) / 1e6),
            "mean_force_kn_per_m": result.mean_force / 1e3, "mean_peak_force_kn_per_m": result.mean_peak_force / 1e3}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folders", nargs="+", type=Path)
    parser.add_argument("--out", type=Path, default=Path("benchmarks/cut-zone-pressure.json"))
    args = parser.parse_args()
    rows = [cut_zone(f) for f in args.folders]
    for r in rows:
        print(f"{r['ambient_pressure_mpa']:5g} MPa: at or below the floor {100 * r['share_at_floor']:4.1f} %, excess mean "
              f"{r['mean_excess_mpa']:6.2f}, p10 {r['p10_excess_mpa']:6.2f}, p1 {r['p1_excess_mpa']:6.2f} MPa "
              f"(deepest {r['deepest_possible_suction_mpa'] or float('-inf'):6.2f}); mean peak "
              f"{r['mean_peak_force_kn_per_m']:6.1f} kN/m")
    args.out.write_text(json.dumps({"machine": platform.node(), "smsdem": sd.__version__, "runs": rows}, indent=1) + "\n")


if __name__ == "__main__":
    main()
