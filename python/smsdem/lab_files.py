"""The folder a virtual lab test writes (`smsdem lab`, a lab result's `save`): summary.json, its
curves and crack logs as CSV (pandas.read_csv, numpy.genfromtxt) and its figures/.

Strains are fractions (shortening, widening and compaction positive), stresses Pa, forces N/m;
the crack logs have a cut's cracks.csv columns. The specimen as the test left it is
snapshots.pvd for ParaView (snapshots/particles_end.vtp with each grain's displacement_m,
bonds_end.vtp, the bonds still intact, and cracks_end.vtp). A biaxial result writes each
confinement's files, named by its confining stress: curve_2MPa.csv, cracks_2MPa.csv,
figures/cracks_2MPa.png, snapshots_2MPa.pvd.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from . import vtk
from .io import make_room_for_run, write_csv, write_json, write_state
from .records import crack_columns

#: The uniaxial curve's columns; the biaxial curves take them in this order, then their own.
_COMPRESSION = ["axial_strain", "lateral_strain", "axial_stress_pa", "cracks_tensile", "cracks_shear"]


def confinement(sigma3: float) -> str:
    """A biaxial test's name in its files, its confining stress (Pa) in MPa: "2MPa"."""
    return f"{sigma3 / 1e6:.6g}MPa"


def curves(result) -> dict[str, tuple[list[str], list]]:
    """The curve files of a lab result: file name -> (column names, columns)."""
    from .lab import BiaxialResult, BrazilianResult, CompressionResult

    if isinstance(result, CompressionResult):
        r = result
        return {"curve.csv": ([*_COMPRESSION, "gauge_strain"], [r.axial_strain, r.lateral_strain, r.axial_stress,
                                                                 r.cracks_tensile, r.cracks_shear, r.gauge_strain])}
    if isinstance(result, BrazilianResult):
        r = result
        return {"curve.csv": (["closure_m", "force_n_per_m", "cracks_tensile", "cracks_shear"],
                              [r.closure, r.force, r.cracks_tensile, r.cracks_shear])}
    if isinstance(result, BiaxialResult):
        header = [*_COMPRESSION, "confining_stress_pa", "volumetric_strain"]
        return {f"curve_{confinement(s3)}.csv": (header, [c.axial_strain, c.lateral_strain, c.axial_stress, c.cracks_tensile,
                                                          c.cracks_shear, c.confining_stress, result.volumetric_strain(k)])
                for k, (s3, c) in enumerate(zip(result.confining_pa, result.curves))}
    raise TypeError(f"result: a result of smsdem.lab, got {type(result).__name__}")


def crack_logs(result) -> dict:
    """The crack log files of a lab result: file name -> Simulation.cracks rows."""
    from .lab import BiaxialResult

    if isinstance(result, BiaxialResult):
        return {f"cracks_{confinement(s3)}.csv": c.cracks for s3, c in zip(result.confining_pa, result.curves)}
    return {"cracks.csv": result.cracks}


def ends(result) -> dict[str, tuple]:
    """Where each test of a lab result left its specimen: tag -> (centres at the end (n, 2) m,
    crack log, simulated time at the end s)."""
    from .lab import BiaxialResult

    if isinstance(result, BiaxialResult):
        return {confinement(s3): (c.positions_at_end, c.cracks, c.time_at_end)
                for s3, c in zip(result.confining_pa, result.curves)}
    # (None: a result kept from before either was recorded)
    return {"end": (getattr(result, "positions_at_end", None), result.cracks, getattr(result, "time_at_end", None))}


def intact_at_end(bond_pairs: np.ndarray, cracks: np.ndarray) -> np.ndarray:
    """Which of the specimen's bonds (i < j) no crack of the log broke, (m,) bool."""
    n = int(bond_pairs.max()) + 1 if len(bond_pairs) else 0
    return ~np.isin(bond_pairs[:, 0] * n + bond_pairs[:, 1], cracks["i"] * n + cracks["j"])


def _save_ends(result, out: Path) -> None:
    spec = result.specimen
    for tag, (x, cracks, time) in ends(result).items():
        if x is None:
            continue
        (out / "snapshots").mkdir(exist_ok=True)
        fields = {"displacement_m": x - spec.positions, "soft": spec.soft}
        # The time ParaView shows, as a cut's snapshots carry theirs.
        when = {} if time is None else {"TimeValue": time}
        names = write_state(out / "snapshots", tag, x, spec.radii, fields, spec.bond_pairs,
                            intact_at_end(spec.bond_pairs, cracks), cracks, when)
        pvd = "snapshots.pvd" if tag == "end" else f"snapshots_{tag}.pvd"
        vtk.write_collection(out / pvd, [(time or 0.0, part, f"snapshots/{name}") for part, name in enumerate(names)])


class SavedToFolder:
    """What a lab result can do with its folder."""

    def save(self, out, *, overwrite: bool = False, figures: bool = True, snapshots: bool = True) -> Path:
        """Write the folder `smsdem lab` writes into `out`: summary.json, the curves and crack logs as
        CSV, figures/ (unless not `figures`) and the specimen at the end for ParaView (unless not
        `snapshots`); an earlier run there is refused unless `overwrite`."""
        return save(self, out, overwrite=overwrite, figures=figures, snapshots=snapshots)


def save(result, out, *, overwrite: bool = False, figures: bool = True, snapshots: bool = True) -> Path:
    """Write `result`'s folder into `out` (a folder holding an earlier run is refused unless
    `overwrite`, which removes that run's files first), its figures/ only if `figures` and its
    snapshots (the specimen at the end, .pvd and snapshots/) only if `snapshots`: a calibration's
    many tests need the numbers alone. Returns the folder's Path."""
    from . import _validate as check
    from .lab_figures import save_lab_figures

    out = Path(out)
    files = curves(result)  # refuses what is no lab result before anything is touched
    figures, snapshots = check.flag("figures", figures), check.flag("snapshots", snapshots)
    make_room_for_run(out, "out", overwrite=check.flag("overwrite", overwrite), resume="", replace="overwrite=True")
    out.mkdir(parents=True, exist_ok=True)
    for name, (header, columns) in files.items():
        write_csv(out / name, header, columns)
    for name, log in crack_logs(result).items():
        columns = crack_columns(log)
        write_csv(out / name, list(columns), list(columns.values()))
    if snapshots:
        _save_ends(result, out)
    write_json(out / "summary.json", result.summary())
    if figures:
        save_lab_figures(result, out / "figures")
    return out
