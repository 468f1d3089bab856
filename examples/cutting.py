"""The paper's cutting case from Python: a wedge cutting the black SMS sample under water pressure.

    python examples/cutting.py                      # 60 x 24 mm block (scale 0.2), 20 MPa, 20 mm of cut
    python examples/cutting.py --pressure 30MPa --scale 0.3 --distance 30mm
    python examples/cutting.py --smoke              # a short cut for CI, asserting physical bounds

Writes the result folder (summary.json, CSV tables, VTK snapshots for ParaView, figures) and prints
the numbers the paper reports: mean and mean peak cutting force, cracks by mode, chips and the
specific energy.
"""

from __future__ import annotations

import argparse

import smsdem as sd


def cut(scale: float, pressure, distance, progress: bool = True) -> sd.Result:
    """`pressure` in Pa and `distance` in m, as numbers or text with units ("30MPa", "30mm")."""
    # The paper's block (300 x 120 mm) and cutting depth (15 mm), shrunk by `scale`; particle sizes
    # stay those of the rock (radii 0.5-0.75 mm).
    block = sd.Specimen.rectangle(width=0.30 * scale, height=0.12 * scale, rock=sd.BLACK, seed=1)
    cutter = sd.Cutter.wedge(tip_angle=60, inclination=45, depth=0.015 * scale, speed=1.0)
    sim = sd.Simulation(block, cutter, fluid=sd.SEAWATER, ambient_pressure=pressure)
    return sim.run(distance=distance, progress=progress)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scale", type=float, default=0.2, help="geometry scale, 1 = the paper's")
    ap.add_argument("--pressure", default="20MPa", help="ambient water pressure, Pa or e.g. 30MPa")
    ap.add_argument("--distance", default=None, help="cut distance, m or e.g. 30mm (default 0.1 m times the scale)")
    ap.add_argument("--out", default="runs/cutting", help="result folder")
    ap.add_argument("--smoke", action="store_true", help="a short cut for CI that asserts physical bounds")
    args = ap.parse_args()
    if args.smoke:
        args.scale, args.distance = 0.1, 0.006
    result = cut(args.scale, args.pressure, args.distance or 0.1 * args.scale, progress=not args.smoke)
    result.save(args.out, overwrite=True)  # the example's own folder: each run replaces the last
    s = result.summary()
    print(f"{s['particles']} particles, {s['steps']} steps, {s['wall_time_s']:.0f} s; cut {s['cut_distance_m'] * 1e3:.1f} mm")
    print(f"mean force {(s['mean_force_n_per_m'] or float('nan')) / 1e3:.2f} kN/m; mean peak force "
          f"{(s['mean_peak_force_n_per_m'] or float('nan')) / 1e3:.2f} kN/m over {s['peaks']} peaks")
    print(f"cracks {s['cracks_tensile']} tensile, {s['cracks_shear']} shear; {s['fragments']} chips; "
          f"specific energy {(s['specific_energy_j_per_m3'] or float('nan')) / 1e6:.3g} MJ/m^3")
    print(f"wrote {args.out}")
    if args.smoke:
        e = s["energy_j_per_m"]
        assert s["mean_force_n_per_m"] > 0, "the rock must resist the tool's advance"
        assert s["cracks_tensile"] + s["cracks_shear"] > 0, "cutting must break bonds"
        assert s["fragments"] > 0 and s["specific_energy_j_per_m3"] > 0, "cutting must remove rock"
        # Every joule supplied (by the tool, and by the water) is found stored or dissipated.
        supplied = e["boundary_work"] + abs(e["fluid_work"])
        assert abs(e["balance"]) < 1e-3 * supplied, e  # to the step's discrete work, 6e-5 measured


if __name__ == "__main__":
    main()
