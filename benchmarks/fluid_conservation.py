"""How much pore fluid each Laplacian keeps: a Gaussian pressure bump (1 MPa, sigma 3 mm) spreading in a
fixed, disordered 60 x 60 block (radii 0.4-0.5 mm, centres jittered by up to 0.075 mm) far from its
drained edges; the fluid is sum_i V_i (p_i - p0), V_i proportional to R_i^2. "consistent" (the
default, renormalised per particle) at k = 2.5e-15 m^2, "paper" (Eq. 11, half the Laplacian) at
twice that, so both spread alike.

    python benchmarks/fluid_conservation.py
"""

import numpy as np

import smsdem as sd


def main() -> None:
    rng = np.random.default_rng(2)
    x = sd.hexagonal_lattice(60, 60, 0.5e-3)
    r = 0.5e-3 * (1.0 - 0.2 * np.random.default_rng(1).random(len(x)))
    x = x + 0.15e-3 * (rng.random(x.shape) - 0.5)
    c = 0.5 * (x.min(axis=0) + x.max(axis=0))
    bump = 1e6 * np.exp(-((x - c) ** 2).sum(axis=1) / (2 * 3e-3**2))
    for diffusion, k in (("consistent", 2.5e-15), ("paper", 5e-15)):
        sim = sd.Simulation.from_particles(x, r, density=2700.0, contact=sd.BLACK.contact, fixed=np.ones(len(x), bool),
                                           fluid=sd.PoreFluid(permeability=k, diffusion=diffusion))
        sim.set_pore_pressure(bump)
        before = (r**2 * sim.pore_pressure).sum()
        kept = []
        for t in (1e-3, 2e-3, 4e-3):
            sim.run(t - sim.time)
            kept.append(float((r**2 * sim.pore_pressure).sum() / before))
        print(f"{diffusion:10s} k {k:.1e} m^2: fluid kept at 1, 2, 4 ms {', '.join(f'{v:.5f}' for v in kept)}; "
              f"peak {sim.pore_pressure.max() / 1e3:.1f} kPa, largest at the drained edge {np.abs(sim.pore_pressure[sim.boundary]).max():g} Pa")


if __name__ == "__main__":
    main()
