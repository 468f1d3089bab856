"""How far the symmetric pressure gradient's zero-order error goes in a cut at 30 MPa.

The fluid force on grain i is -A_i grad p_i with the symmetric form
grad p_i = sum_j V_j (e_i + e_j) F_ij dx_ij of the excess e = p - p0 (docs/decisions.md). It is
the difference form sum_j V_j (e_j - e_i) F dx plus an own-pressure term 2 e_i S_i, with
S_i = sum_j V_j F_ij dx_ij, which is zero only where the neighbours' volumes sit symmetrically. In
a packing of radii 0.5-0.75 mm it is not, even far from any surface. This script measures S in
the `smsdem cut` block, then stops that cut (at 30 MPa) every millimetre and splits each grain's
force into the difference form's and the own-pressure term's, against the soft bonds' tensile
capacity.

    python benchmarks/gradient_error.py --out benchmarks/gradient-error.json
"""
import argparse
import json
import platform
import subprocess
import warnings

import numpy as np
from scipy.spatial import cKDTree

import smsdem as sd


def weights(x, volumes, h):
    """Per particle: its kernel neighbours j and w_ij = V_j F_ij (m^-2 per m^2: F = -W'/r, m^-4),
    so that grad_i W_ij = F_ij (x_j - x_i)."""
    tree = cKDTree(x)
    out = []
    for i, js in enumerate(tree.query_ball_point(x, 2 * h)):
        js = np.array([j for j in js if j != i], dtype=int)
        r = np.hypot(*(x[js] - x[i]).T)
        out.append((js, volumes[js] * 35.0 / (4 * np.pi * h**4) * (1 - r / (2 * h)) ** 3))
    return out


def split(x, excess, w):
    """(N, 2) gradients of the excess (Pa/m): the symmetric form and its own-pressure term 2 e_i S_i."""
    sym, own = np.zeros_like(x), np.zeros_like(x)
    for i, (js, wi) in enumerate(w):
        dx = x[js] - x[i]
        sym[i] = ((excess[i] + excess[js]) * wi) @ dx
        own[i] = 2 * excess[i] * (wi @ dx)
    return sym, own


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="benchmarks/gradient-error.json")
    ap.add_argument("--distance", type=float, default=12e-3, help="m of cut, stopped every millimetre")
    args = ap.parse_args()
    warnings.simplefilter("ignore")
    case = sd.Case(scale=0.2, pressure=30e6)  # `smsdem cut --pressure 30MPa`
    spec = case.specimen()
    fluid = case.fluid()
    h = fluid.smoothing_length
    sim = sd.Simulation(spec, case.cutter(), fluid=fluid, ambient_pressure=case.pressure, backend="cpu")
    x, r = sim.positions, sim.radii
    area = np.pi * r**2
    volumes = area / (1 - sim.porosity)
    far = cKDTree(x[sim.boundary]).query(x)[0] > 2 * h  # a full support: no free surface within it
    s = np.array([wi @ (x[js] - x[i]) for i, (js, wi) in enumerate(weights(x, volumes, h))])
    s_far = np.hypot(*s[far].T)
    report = {"machine": platform.processor() or platform.machine(),
              "commit": subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip(),
              "particles": len(x), "smoothing_length_m": h,
              "S_full_support_per_m": {"mean": float(s_far.mean()), "p95": float(np.percentile(s_far, 95)),
                                       "max": float(s_far.max())}, "stops": []}
    # A soft bond's tensile capacity: 5 % of the bond strength over the mean grain's section 2 R t.
    rock = spec.rock
    capacity = 0.05 * rock.bond.tensile_strength * 2 * r.mean()
    report["soft_bond_tensile_capacity_n_per_m"] = capacity
    print(f"{len(x)} particles; |S| where the support is full: mean {s_far.mean():.1f}, 95 % {np.percentile(s_far, 95):.1f} 1/m")
    # A uniform suction of 10 MPa inside (the free surface held at the ambient pressure), which
    # should push no grain whose support is full.
    still = sd.Simulation(spec, case.cutter(), fluid=fluid, ambient_pressure=case.pressure, backend="cpu")
    still.set_pore_pressure(np.where(still.boundary, case.pressure, case.pressure - 10e6))
    uniform = np.hypot(*still.fluid_force[far].T)
    report["uniform_10MPa_suction_full_support_n_per_m"] = {"mean": float(uniform.mean()), "max": float(uniform.max())}
    print(f"a uniform 10 MPa suction: {uniform.mean():.0f} N/m on a grain of full support on average, {uniform.max():.0f} at most")
    cut = 0.0
    while cut < args.distance - 1e-9:
        cut += 1e-3
        sim.run(distance=1e-3)  # a millimetre more
        x = sim.positions
        excess = sim.pore_pressure - case.pressure
        sym, own = split(x, excess, weights(x, volumes, h))
        check = -sym * area[:, None]
        force = sim.fluid_force
        mismatch = float(np.abs(check - force).max() / np.abs(force).max())
        sucked = excess < -0.25 * case.pressure
        if not sucked.any():
            continue
        f_sym = np.hypot(*(sym * area[:, None])[sucked].T)
        f_own = np.hypot(*(own * area[:, None])[sucked].T)
        f_diff = np.hypot(*((sym - own) * area[:, None])[sucked].T)
        stop = {"distance_m": cut, "grains_below_quarter_ambient": int(sucked.sum()),
                "force_vs_core_max_relative": mismatch,
                "median_n_per_m": {"symmetric": float(np.median(f_sym)), "own_term": float(np.median(f_own)),
                                   "difference_form": float(np.median(f_diff))},
                "own_term_p95_n_per_m": float(np.percentile(f_own, 95)),
                "own_over_symmetric_median": float(np.median(f_own / np.maximum(f_sym, 1e-30))),
                "own_above_soft_capacity": float(np.mean(f_own > capacity))}
        report["stops"].append(stop)
        print(f"{cut * 1e3:.0f} mm: {stop['grains_below_quarter_ambient']} grains below -7.5 MPa; force median "
              f"symmetric {stop['median_n_per_m']['symmetric']:.0f}, own term {stop['median_n_per_m']['own_term']:.0f} "
              f"(95 % {stop['own_term_p95_n_per_m']:.0f}), difference form {stop['median_n_per_m']['difference_form']:.0f} N/m; "
              f"own/symmetric {stop['own_over_symmetric_median']:.2f}; own > soft bond {100 * stop['own_above_soft_capacity']:.0f} %; "
              f"check {mismatch:.1e}")
    with open(args.out, "w") as f:
        json.dump(report, f, indent=1)


if __name__ == "__main__":
    main()
