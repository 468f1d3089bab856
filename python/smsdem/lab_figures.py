"""Figures of the virtual lab tests (smsdem.lab): the loading curve with the crack counts, the
specimen with its cracks coloured by mode, and the Mohr-Coulomb envelope through the biaxial peaks.

Each function takes a result of smsdem.lab and returns a matplotlib Figure, built without pyplot
as in smsdem.plot. Inputs are SI; the figures show MPa, kN/m, mm and percent strain.
"""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
from matplotlib.figure import Figure

from .lab import BiaxialResult, BrazilianResult, CompressionResult
from .lab_files import confinement
from .plot import KN, MM, MODE_COLOURS, MPA, _draw_particles, _figure, _save, draw_cracks


def _crack_axis(ax, x, tensile, shear):
    """The cumulative crack counts on a second y axis, tensile and shear in their mode colours."""
    twin = ax.twinx()
    twin.plot(x, tensile, color=MODE_COLOURS["tensile"], lw=0.9, ls="--", label="tensile cracks")
    twin.plot(x, shear, color=MODE_COLOURS["shear"], lw=0.9, ls="--", label="shear cracks")
    twin.set_ylabel("cracks (cumulative)")
    twin.set_ylim(bottom=0.0)  # its zero on the load's, which starts at 0 too
    twin.legend(fontsize=8, loc="center right")


def curve(result, *, ax=None) -> Figure:
    """The loading curve with the cumulative cracks: axial stress against axial strain for a
    uniaxial test (the UCS and the secant modulus marked), force against closure for a Brazilian
    disk (its tensile strength in the title), one stress-strain curve per confinement for biaxial
    tests."""
    fig, ax = _figure(ax=ax)
    rock = result.specimen.rock.name
    if isinstance(result, CompressionResult):
        strain = 100.0 * result.axial_strain
        ax.plot(strain, result.axial_stress * MPA, color="k", lw=1.2, label="axial stress")
        ax.plot(strain, strain / 100.0 * result.young_modulus_pa * MPA, color="0.5", lw=0.8, ls=":",
                label=f"E = {result.young_modulus_pa / 1e9:.2f} GPa (secant at half the peak)")
        ax.set_ylim(0.0, 1.1 * result.ucs_pa * MPA)
        ax.set(xlabel="axial strain (%)", ylabel="axial stress (MPa)",
               title=f"Uniaxial compression \u2014 {rock}: UCS {result.ucs_pa * MPA:.2f} MPa")
        _crack_axis(ax, strain, result.cracks_tensile, result.cracks_shear)
    elif isinstance(result, BrazilianResult):
        closure = result.closure * MM
        ax.plot(closure, result.force * KN, color="k", lw=1.2, label="force")
        ax.set_ylim(bottom=0.0)
        ax.set(xlabel="closure of the jaws (mm)", ylabel="force (kN/m)",
               title=f"Brazilian disk \u2014 {rock}: tensile strength {result.tensile_strength_pa * MPA:.2f} MPa")
        _crack_axis(ax, closure, result.cracks_tensile, result.cracks_shear)
    elif isinstance(result, BiaxialResult):
        for sigma3, curve in zip(result.confining_pa, result.curves):
            ax.plot(100.0 * curve.axial_strain, curve.axial_stress * MPA, lw=1.2, label=f"confined at {sigma3 * MPA:g} MPa")
        ax.set(xlabel="axial strain (%)", ylabel="axial stress (MPa)", title=f"Biaxial compression \u2014 {rock}")
    else:
        raise TypeError(f"result: a result of smsdem.lab, got {type(result).__name__}")
    ax.legend(fontsize=8, loc="upper left")
    return fig


def specimen_cracks(result, *, test: int | None = None, ax=None) -> Figure:
    """The specimen as packed (light grey disks) with every crack of the test at the place it formed,
    tensile red and shear blue; of a biaxial result, the `test`-th test's (by confining_pa's order)."""
    if isinstance(result, BiaxialResult):
        if test is None:
            raise TypeError("test: which biaxial test's cracks (an index into confining_pa)")
        cracks, confined = result.curves[test].cracks, f", confined at {result.confining_pa[test] * MPA:g} MPa"
    elif isinstance(result, (CompressionResult, BrazilianResult)):
        cracks, confined = result.cracks, ""
    else:
        raise TypeError(f"result: a result of smsdem.lab, got {type(result).__name__}")
    spec = result.specimen
    fig, ax = _figure((5.5, 5.5) if isinstance(result, BrazilianResult) else (5.0, 6.0), ax=ax)
    _draw_particles(ax, SimpleNamespace(radii=spec.radii), SimpleNamespace(positions=spec.positions), cutter=False)
    draw_cracks(ax, cracks, spec.radii)
    ax.set_title(f"Cracks \u2014 {spec.rock.name}{confined}")
    return fig


def envelope(result: BiaxialResult, *, ax=None) -> Figure:
    """The biaxial peaks against their confinement with the Mohr-Coulomb line fitted through them
    (sigma1 = sigma_c + q sigma3), its cohesion and friction angle in the legend."""
    fig, ax = _figure((6.0, 4.5), ax=ax)
    s3 = np.asarray(result.confining_pa) * MPA
    ax.plot(s3, np.asarray(result.peak_stress_pa) * MPA, "o", color="k", label="peak stress")
    if result.fit is not None:
        line = np.linspace(0.0, 1.1 * s3.max(), 50)
        f = result.fit
        ax.plot(line, f.ucs_pa * MPA + f.slope * line, color="tab:red", lw=1.0,
                label=f"Mohr-Coulomb: envelope c {f.cohesion_pa * MPA:.2f} MPa, phi {f.friction_angle_deg:.1f} deg")
    ax.set(xlabel="confining stress sigma3 (MPa)", ylabel="peak axial stress sigma1 (MPa)",
           title=f"Envelope \u2014 {result.specimen.rock.name}")
    ax.set_xlim(left=0.0)
    ax.legend(fontsize=8, loc="upper left")
    return fig


def dilatancy(result: BiaxialResult, *, ax=None) -> Figure:
    """Each biaxial test's volumetric (area) strain against its axial strain, compression positive:
    the rise is compaction, the fall after it the dilatancy of a cracking rock, which in a cut
    under water sucks the pore pressure down."""
    if not isinstance(result, BiaxialResult):
        raise TypeError(f"result: a biaxial result, got {type(result).__name__}")
    fig, ax = _figure((6.0, 4.5), ax=ax)
    for k, (sigma3, curve) in enumerate(zip(result.confining_pa, result.curves)):
        ax.plot(100.0 * curve.axial_strain, 100.0 * result.volumetric_strain(k), lw=1.2, label=f"confined at {sigma3 * MPA:g} MPa")
    ax.axhline(0.0, color="0.5", lw=0.8)
    ax.set(xlabel="axial strain (%)", ylabel="volumetric strain (%, compression positive)",
           title=f"Dilatancy — {result.specimen.rock.name}")
    ax.legend(fontsize=8, loc="best")
    return fig


def save_lab_figures(result, out_dir) -> list[Path]:
    """Write the figures of one lab test as PNGs into `out_dir`: curve.png, and cracks.png (uniaxial,
    Brazilian) or envelope.png, dilatancy.png and each test's cracks_2MPa.png (biaxial)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    figures = {"curve": curve(result)}
    if isinstance(result, BiaxialResult):
        figures["envelope"] = envelope(result)
        figures["dilatancy"] = dilatancy(result)
        for k, sigma3 in enumerate(result.confining_pa):
            figures[f"cracks_{confinement(sigma3)}"] = specimen_cracks(result, test=k)
    else:
        figures["cracks"] = specimen_cracks(result)
    return [_save(fig, out / f"{name}.png") for name, fig in figures.items()]
