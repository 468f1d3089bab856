"""The paper's block cut as `smsdem cut --scale 1 --damping 0.4` cuts it, but with what a Case
cannot set: another pore fluid, or a hook on the Simulation before it runs. The variants'
scripts (no_cavitation.py, crack_drainage.py) share it."""

from __future__ import annotations

import smsdem as sd


def cut(case: sd.Case, out, *, fluid: sd.PoreFluid | None = None, prepare=None) -> sd.Result:
    """Cut `case` with `fluid` in place of its own (None: its own), `prepare(sim)` called on the
    Simulation first; saves the result into `out` and prints its forces."""
    sim = sd.Simulation(case.specimen(progress=True), case.cutter(), fluid=fluid or case.fluid(),
                        ambient_pressure=case.pressure, damping=case.damping, snapshot_interval=case.snapshot_interval,
                        threads=case.threads)
    if prepare is not None:
        prepare(sim)
    result = sim.run(distance=case.distance, progress=True)
    result.save(out)
    s = result.summary()
    print(f"mean force {s['mean_force_n_per_m'] / 1e3:.2f} kN/m, mean peak {s['mean_peak_force_n_per_m'] / 1e3:.2f} "
          f"kN/m ({s['peaks']} peaks); wrote {out}")
    return result
