"""Figures of one cutting run and of a pressure sweep, after Dai, Li & Li (2022).

Every figure function takes a cutting result ``r`` (see :func:`save_figures` for the attributes it
reads) and returns a :class:`matplotlib.figure.Figure`; given ``ax=`` (any matplotlib Axes, a
notebook's ``plt.subplots`` grid included), it draws there and returns that Axes' figure. Figures are
built on ``Figure`` objects directly, never through pyplot, so nothing opens a window or lingers in a
global registry; saving uses matplotlib's Agg renderer.

Inputs are SI (m, s, N/m, Pa, J/m^3, m^2); the figures show the paper's units: positions and cut
distance in mm, forces in kN/m, pressures in MPa, areas in mm^2 and specific energy in MJ/m^3.
"""

from __future__ import annotations

import os
from pathlib import Path

import matplotlib
import numpy as np
from matplotlib.collections import EllipseCollection, LineCollection
from matplotlib.colors import Normalize, to_rgba, to_rgba_array
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon

from . import _validate as check

MM = 1e3  # m -> mm
KN = 1e-3  # N/m -> kN/m
MPA = 1e-6  # Pa -> MPa
DPI = 150
GREY = "0.85"  # the main body / background particles
MODE_COLOURS = {"tensile": "tab:red", "shear": "tab:blue"}
_TAB20 = np.array([c for k, c in enumerate(matplotlib.colormaps["tab20"].colors) if k not in (14, 15)])  # no greys


# ----------------------------------------------------------------------------------------- helpers

def _title(r, what: str, snap=None) -> str:
    """'<what> - <rock>, <pressure> MPa' from ``r.case``; with `snap`, the cut distance it shows."""
    rock = r.case.get("rock", "?")
    p = float(r.case.get("ambient_pressure_pa", 0.0)) * MPA
    at = "" if snap is None else f", at {snap.distance * MM:.1f} mm of cut"
    return f"{what} \u2014 {rock}, {p:g} MPa{at}"


def _figure(size=(7.0, 4.5), ax=None) -> tuple[Figure, object]:
    """A new figure of `size` (inches) and its axes, or `ax`'s figure and `ax`: every figure
    function takes `ax=` to draw into a grid of subplots (a notebook's) instead."""
    if ax is not None:
        return ax.figure, ax
    fig = Figure(figsize=size, layout="constrained")
    return fig, fig.add_subplot()


def _draw_particles(ax, r, snap, *, colour=GREY, values=None, cmap="viridis", norm=None,
                    window=None, cutter=True):
    """Draw the particles of ``snap`` as true-size disks in one EllipseCollection (mm, equal aspect).

    ``colour`` is one colour or one per particle; ``values`` (one per particle) instead colours them
    through ``cmap``/``norm``. ``window`` = (xmin, xmax, ymin, ymax) in m keeps only the particles
    touching it and zooms there; otherwise the view spans all particles (a cutting run's figures
    pass ``_block_window``). The cutter polygon is drawn on top when ``cutter``. Returns the
    collection (for a colorbar).
    """
    x = np.asarray(snap.positions, dtype=float)
    rad = np.asarray(r.radii, dtype=float)
    if window is None:
        window = _padded((x - rad[:, None]).min(axis=0), (x + rad[:, None]).max(axis=0))
    keep = _in_window(x, rad, window)
    d = 2.0 * rad[keep] * MM
    coll = EllipseCollection(d, d, np.zeros_like(d), units="xy", offsets=x[keep] * MM,
                             offset_transform=ax.transData, linewidths=0)
    if values is not None:
        coll.set_array(np.asarray(values, dtype=float)[keep])
        coll.set_cmap(cmap)
        coll.set_norm(norm if norm is not None else Normalize())
        coll.autoscale_None()
    else:
        rgba = to_rgba_array(colour)
        coll.set_facecolor(rgba[keep] if len(rgba) == len(x) else rgba)
    ax.add_collection(coll, autolim=False)
    if cutter:
        ax.add_patch(Polygon(np.asarray(snap.cutter) * MM, closed=True, facecolor="0.35",
                             edgecolor="k", linewidth=0.8, zorder=3))
    ax.set_xlim(window[0] * MM, window[1] * MM)
    ax.set_ylim(window[2] * MM, window[3] * MM)
    ax.set_aspect("equal")
    ax.set_xlabel("x (mm)")
    ax.set_ylabel("y (mm)")
    return coll


def _block_window(r, snap):
    """A window (m) on the block as packed and the cutter now, with room above the surface for the
    chips riding up the rake face (a quarter of the block's height). Grains flung further stay out
    of view: spanning them shrank a 300 mm block to a corner of the figure."""
    x0, rad = np.asarray(r.initial_positions, dtype=float), np.asarray(r.radii, dtype=float)
    cutter = np.asarray(snap.cutter, dtype=float)
    lo = np.minimum((x0 - rad[:, None]).min(axis=0), cutter.min(axis=0))
    hi = np.maximum((x0 + rad[:, None]).max(axis=0), cutter.max(axis=0))
    hi[1] = max(hi[1], (x0[:, 1] + rad).max() + 0.25 * np.ptp(x0[:, 1]))
    return _padded(lo, hi)


def _padded(lo, hi):
    """The window (xmin, xmax, ymin, ymax) from corner ``lo`` to ``hi``, 3 % of its larger side wider
    on every side."""
    pad = 0.03 * (hi - lo).max()
    return (lo[0] - pad, hi[0] + pad, lo[1] - pad, hi[1] + pad)


def _in_window(x, rad, window) -> np.ndarray:
    """Which disks (centres ``x``, radii ``rad``, m) touch ``window`` (m), (N,) bool."""
    x0, x1, y0, y1 = window
    return (x[:, 0] + rad > x0) & (x[:, 0] - rad < x1) & (x[:, 1] + rad > y0) & (x[:, 1] - rad < y1)


def _cracks(r):
    """The crack record and its modes as strings."""
    return r.cracks, np.asarray(r.cracks["mode"]).astype(str)


def _tip_window(r, snap, depths: float = 6.0):
    """A square window (m) ``depths`` cutting depths wide centred on the cutter tip."""
    tip = snap.tip
    h = 0.5 * depths * r.case["depth_m"]
    return (tip[0] - h, tip[0] + h, tip[1] - h, tip[1] + h)


def _mark_engagement(ax, r) -> None:
    """A dotted green vertical line where the engaged cut, which the run's forces average, begins
    (green: the grey dotted line is Nishimatsu's force, THEORY_STYLES)."""
    engage = r.case["engage_distance_m"] * MM
    ax.axvline(engage, color="tab:green", ls=":", lw=1, label=f"engaged from {engage:.1f} mm")


#: How the figures draw cutting theory's forces (smsdem.theory.for_cut).
THEORY_STYLES = {"nishimatsu": ":", "evans": "-."}


def fit_line(x, y) -> tuple[float, float]:
    """Least-squares slope ``a`` and intercept ``b`` of y = a x + b over the finite points (nan if < 2)."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    if ok.sum() < 2 or np.ptp(x[ok]) == 0:
        return float("nan"), float("nan")
    a, b = np.polyfit(x[ok], y[ok], 1)
    return float(a), float(b)


def fit_label(a: float, b: float) -> str:
    """The legend text of a line fit, e.g. ``"y = 1.43x + 58.70"`` (2 decimals)."""
    return f"y = {a:.2f}x {'-' if b < 0 else '+'} {abs(b):.2f}"


# ------------------------------------------------------------------------------- one-run figures

def force_history(r, *, ax=None) -> Figure:
    """Fx and Fy on the tool (kN/m) against cut distance (mm), Fx peaks marked, mean force and mean
    peak force as dashed lines (paper Figs. 11 and 15), a dotted one where the engaged cut they
    average begins (green), and grey ones at Nishimatsu's (dotted) and Evans's (dash-dotted) peak force
    for the tool in the dry rock where the case holds them (their values in the legend: the axis
    is the forces', and Evans's, with the tool's friction, may lie far above). Fx > 0 opposes the tool's advance."""
    fig, ax = _figure(ax=ax)
    d = np.asarray(r.distance) * MM
    f = np.asarray(r.tool_force) * KN
    ax.plot(d, f[:, 0], color="tab:blue", lw=0.8, label="$F_x$ (cutting)")
    ax.plot(d, f[:, 1], color="tab:orange", lw=0.8, label="$F_y$ (normal; the thrust is $-F_y$)")
    peaks = np.asarray(r.peaks, dtype=int)
    if peaks.size:
        ax.plot(d[peaks], f[peaks, 0], "v", color="tab:red", ms=4, label=f"peaks ({peaks.size})")
    _mark_engagement(ax, r)
    if np.isfinite(r.mean_force):  # nan when the cut never engaged (its warning says how far to cut)
        ax.axhline(r.mean_force * KN, color="k", ls="--", lw=1, label=f"mean {r.mean_force * KN:.2f} kN/m")
    if np.isfinite(r.mean_peak_force):
        ax.axhline(r.mean_peak_force * KN, color="tab:red", ls="--", lw=1,
                   label=f"mean peak {r.mean_peak_force * KN:.2f} kN/m")
    forces = ax.get_ylim()
    for name, force in (r.case.get("cutting_theory_n_per_m") or {}).items():
        ax.axhline(force * KN, color="0.5", ls=THEORY_STYLES[name], lw=1, label=f"{name.capitalize()}, dry rock {force * KN:.2f} kN/m")
    ax.set_ylim(forces)
    ax.set_xlabel("cut distance (mm)")
    ax.set_ylabel("force (kN/m)")
    ax.set_title(_title(r, "Cutting force"))
    ax.legend(fontsize=8, loc="best", framealpha=0.8)
    return fig


def cracks(r, *, ax=None) -> Figure:
    """Final particles (light grey disks) with each crack as a short segment along the broken bond's
    crack plane, tensile red and shear blue, at the position where it formed (paper Fig. 12)."""
    fig, ax = _figure((8.0, 5.0), ax=ax)
    snap = r.snapshots[-1]
    _draw_particles(ax, r, snap, window=_block_window(r, snap))
    draw_cracks(ax, r.cracks, r.radii)
    ax.set_title(_title(r, "Cracks", snap))
    return fig


def draw_cracks(ax, cracks, radii) -> None:
    """Each crack of the log `cracks` as a short segment along the broken bond's crack plane, one
    mean diameter of its two particles (`radii`, m) long, tensile red and shear blue, with a legend
    of the counts."""
    c, modes = cracks, np.asarray(cracks["mode"]).astype(str)
    handles = []
    for mode, colour in MODE_COLOURS.items():
        sel = modes == mode
        if sel.any():
            nx, ny = c["nx"][sel].astype(float), c["ny"][sel].astype(float)
            norm = np.hypot(nx, ny)
            ok = norm > 0  # the crack plane is normal to the bond normal; horizontal if it is unknown
            t = np.column_stack([np.where(ok, -ny / np.where(ok, norm, 1.0), 1.0),
                                 np.where(ok, nx / np.where(ok, norm, 1.0), 0.0)])
            rad = np.asarray(radii, dtype=float)
            half = 0.5 * (rad[c["i"][sel]] + rad[c["j"][sel]])[:, None] * t
            mid = np.column_stack([c["x"][sel], c["y"][sel]]).astype(float)
            segs = np.stack([mid - half, mid + half], axis=1) * MM
            ax.add_collection(LineCollection(segs, colors=colour, linewidths=1.2, zorder=2), autolim=False)
        handles.append(Line2D([], [], color=colour, lw=2, label=f"{mode} ({int(sel.sum())})"))
    ax.legend(handles=handles, fontsize=8, loc="lower right")


def cumulative_cracks(r, *, ax=None) -> Figure:
    """Cumulative tensile, shear and total crack counts against cut distance (mm) (paper Fig. 13),
    with where the engaged cut begins; a crack's distance is the tool's cut distance at the time
    it formed."""
    fig, ax = _figure(ax=ax)
    d = np.asarray(r.distance, dtype=float)
    c, modes = _cracks(r)
    at = np.interp(c["time"], r.time, d)
    for name, sel, colour in (("tensile", modes == "tensile", MODE_COLOURS["tensile"]),
                              ("shear", modes == "shear", MODE_COLOURS["shear"]),
                              ("total", np.ones(len(modes), dtype=bool), "k")):
        xs = np.concatenate([[d[0]], np.sort(at[sel]), [d[-1]]]) * MM
        ys = np.concatenate([[0], np.arange(1, sel.sum() + 1), [sel.sum()]])
        # The total dashed: where every crack is tensile it lies on the tensile line, and hid it.
        ax.step(xs, ys, where="post", color=colour, ls="--" if name == "total" else "-", label=f"{name} ({int(sel.sum())})")
    _mark_engagement(ax, r)
    ax.set_xlabel("cut distance (mm)")
    ax.set_ylabel("cumulative cracks")
    ax.set_title(_title(r, "Crack growth"))
    ax.legend(fontsize=8, loc="upper left")
    return fig


def fragment_sizes(r, bins: int = 20, *, ax=None) -> Figure:
    """Histogram of chip areas (mm^2, log-spaced bins) with, on a twin axis, the cumulative
    fraction of chips no larger by number and by area (a sieve's mass passing; the summary's
    fragment_area_d50_m2 is where it crosses a half) (paper Fig. 18). With no chips the figure
    says so."""
    fig, ax = _figure(ax=ax)
    a = np.asarray(r.fragment_areas, dtype=float) * MM**2
    a = a[np.isfinite(a) & (a > 0)]
    ax.set_title(_title(r, "Chip sizes"))
    if a.size == 0:
        ax.text(0.5, 0.5, "no chips", ha="center", va="center", transform=ax.transAxes, fontsize=14)
        ax.set_axis_off()
        return fig
    lo, hi = a.min(), a.max()
    if hi <= lo:
        lo, hi = lo / 1.5, hi * 1.5
    ax.hist(a, bins=np.geomspace(lo, hi, bins + 1), color="tab:blue", alpha=0.7, edgecolor="k", lw=0.5)
    ax.set_xscale("log")
    ax.set_xlabel("chip area (mm$^2$)")
    ax.set_ylabel(f"number of chips (of {a.size})")
    ax2 = ax.twinx()
    s = np.sort(a)
    for passing, style, label in ((np.arange(1, s.size + 1) / s.size, ":", "by number"),
                                  (np.cumsum(s) / s.sum(), "-", "by area (a sieve's mass passing)")):
        ax2.step(np.concatenate([[lo], s]), np.concatenate([[0.0], passing]), where="post", color="tab:red", ls=style,
                 label=label)
    ax2.set_ylim(0, 1.02)
    ax2.set_ylabel("cumulative fraction of chips no larger", color="tab:red")
    ax2.legend(loc="center right", fontsize=8)
    return fig


#: The sinks of the work done on the rock (analysis.WORK_SINKS) as the figures name them.
WORK_SINK_LABELS = {"damping": "local damping", "friction": "friction (contacts, tool)",
                    "bond_break": "bonds breaking", "pore_water": "pore water (grains' work on it)",
                    "stored": "stored at the end (kinetic, strain)"}


def work_budget(r, *, ax=None) -> Figure:
    """Where the tool's work went: the energy ledger's sinks (r.work_shares()) as bars of kJ/m,
    each with its share of the work done on the rock. A run with no work done on the rock (none
    booked: no ledger, or no cut yet) says so."""
    fig, ax = _figure((7.0, 3.5), ax=ax)
    shares = r.work_shares()
    ax.set_title(_title(r, "Where the tool's work went"))
    if shares is None:
        ax.text(0.5, 0.5, "no work done on the rock", ha="center", va="center", transform=ax.transAxes, fontsize=14)
        ax.set_axis_off()
        return fig
    supplied = r.run["energy_j_per_m"]["boundary_work"]
    names = list(WORK_SINK_LABELS)
    work = np.array([shares[k] for k in names]) * supplied * KN
    bars = ax.barh(range(len(names)), work, color=_TAB20[0: 2 * len(names): 2])
    ax.bar_label(bars, labels=[f" {shares[k]:.1%}" for k in names], fontsize=8)
    ax.set_yticks(range(len(names)), [WORK_SINK_LABELS[k] for k in names], fontsize=8)
    ax.invert_yaxis()
    ax.margins(x=0.15)
    ax.set_xlabel(f"energy (kJ/m) of the {supplied * KN:.3g} kJ/m done on the rock "
                  f"(ledger balance {shares['ledger_balance']:+.2%})")
    return fig


def pore_pressure(r, depths: float = 6.0, *, snapshot: int = -1, ax=None) -> Figure:
    """Particles near the cutter tip coloured by gauge pore pressure (MPa; the ambient's at rest),
    in a window ``depths`` cutting depths wide around the tip, with a colorbar (paper Fig. 10), in
    the ``snapshot``-th of ``r.snapshots`` (the last by default). Needs a wet run."""
    snap = check.item("snapshot", snapshot, r.snapshots, "snapshots")
    if snap.pore_pressure is None:
        raise ValueError("pore_pressure: the run was dry (snapshot.pore_pressure is None)")
    fig, ax = _figure((7.0, 6.0), ax=ax)
    window = _tip_window(r, snap, depths)
    coll = _draw_particles(ax, r, snap, values=np.asarray(snap.pore_pressure) * MPA, cmap="coolwarm",
                           window=window)
    lo, hi = coll.norm.vmin, coll.norm.vmax
    if lo is None or not np.isfinite([lo, hi]).all() or hi <= lo:
        mid = lo if lo is not None and np.isfinite(lo) else 0.0
        coll.set_norm(Normalize(mid - 0.5, mid + 0.5))
    fig.colorbar(coll, ax=ax, label="pore pressure, gauge (MPa)", shrink=0.85)
    ax.set_title(_title(r, "Pore pressure", snap))
    return fig


def particles(r, values=None, *, snapshot: int = -1, label: str = "", cmap: str = "viridis", ax=None) -> Figure:
    """The particles of the ``snapshot``-th of ``r.snapshots`` (the last by default) as true-size
    disks over the block and the cutter, coloured by ``values`` (one per particle, in any unit,
    which ``label`` names on the colorbar), or grey without them: the block the run's figures
    draw, with a quantity of one's own, e.g. the excess pore pressure
    ``snap.pore_pressure - r.case["ambient_pressure_pa"]``."""
    snap = check.item("snapshot", snapshot, r.snapshots, "snapshots")
    if values is not None:
        values = check.per_particle("values", values, len(r.radii))
    fig, ax = _figure((8.0, 5.0), ax=ax)
    coll = _draw_particles(ax, r, snap, values=values, cmap=cmap, window=_block_window(r, snap))
    if values is not None:
        fig.colorbar(coll, ax=ax, label=label, shrink=0.85)
    ax.set_title(_title(r, label or "Particles", snap))
    return fig


def boundary(r, *, snapshot: int = -1, ax=None) -> Figure:
    """Particles with the fluid-boundary ones highlighted (paper Fig. 8), in the ``snapshot``-th of
    ``r.snapshots`` (the last by default). Needs a wet run."""
    snap = check.item("snapshot", snapshot, r.snapshots, "snapshots")
    if snap.boundary is None:
        raise ValueError("boundary: the snapshot has no boundary flags (dry run)")
    fig, ax = _figure((8.0, 5.0), ax=ax)
    b = np.asarray(snap.boundary, dtype=bool)
    _draw_particles(ax, r, snap, colour=np.where(b, "tab:orange", GREY), window=_block_window(r, snap))
    ax.legend(handles=[Line2D([], [], ls="", marker="o", color="tab:orange", label=f"boundary ({int(b.sum())})"),
                       Line2D([], [], ls="", marker="o", color=GREY, label="interior")],
              fontsize=8, loc="lower left")
    ax.set_title(_title(r, "Boundary particles", snap))
    return fig


def chips(r, *, snapshot: int = -1, ax=None) -> Figure:
    """Particles coloured by fragment: the main body light grey, each chip its own qualitative colour
    (paper Fig. 17), in the ``snapshot``-th of ``r.snapshots`` (the last by default). As in the
    run's chip count, a piece holding a fixed particle (a stretch of the fixed base torn from the
    rest) is no chip."""
    fig, ax = _figure((8.0, 5.0), ax=ax)
    snap = check.item("snapshot", snapshot, r.snapshots, "snapshots")
    labels = np.asarray(snap.fragment)
    chip = r.on_chips(snapshot)
    _, rank = np.unique(labels[chip], return_inverse=True)
    palette = np.concatenate([_TAB20[0::2], _TAB20[1::2]])  # strong colours first, then the pale ones
    colours = np.tile(to_rgba(GREY)[:3], (len(labels), 1))
    colours[chip] = palette[rank.ravel() % len(palette)]
    window = _block_window(r, snap)
    _draw_particles(ax, r, snap, colour=colours, window=window)
    n = len(np.unique(labels[chip]))
    seen = _in_window(np.asarray(snap.positions, dtype=float), np.asarray(r.radii, dtype=float), window)
    away = n - len(np.unique(labels[chip & seen]))
    ax.set_title(_title(r, f"Chips ({n}" + (f", {away} flung out of view)" if away else ")"), snap))
    return fig


_RUN_FIGURES = {"force_history": force_history, "cracks": cracks, "cumulative_cracks": cumulative_cracks,
                "fragment_sizes": fragment_sizes, "pore_pressure": pore_pressure, "boundary": boundary,
                "chips": chips, "work_budget": work_budget}


def _save(fig: Figure, path: Path) -> Path:
    """Write the PNG atomically (a run killed mid-write leaves the old file or the new one)."""
    tmp = path.with_name(path.name + ".tmp")
    fig.savefig(tmp, dpi=DPI, format="png")
    fig.clear()
    os.replace(tmp, path)
    return path


def save_figures(r, out_dir) -> list[Path]:
    """Write every figure of one cutting result as ``<name>.png`` (150 dpi) into ``out_dir``.

    Names: force_history, cracks, cumulative_cracks, fragment_sizes, pore_pressure, boundary, chips,
    work_budget.
    pore_pressure and boundary are skipped on a dry run (final ``snapshot.pore_pressure is None``);
    boundary is also skipped when the snapshot has no boundary flags. A skipped figure already in
    ``out_dir`` is removed. ``r`` needs: time (n,) s,
    distance (n,) m, tool_force (n, 2) N/m, peaks (int indices), mean_force and mean_peak_force N/m,
    cracks (structured: time, x, y, mode, i, j, nx, ny), radii (N,) m, snapshots[-1] with positions
    (N, 2) m, pore_pressure (N,) Pa or None, boundary (N,) bool or None, fragment (N,) int and cutter
    (k, 2) m, initial_positions (N, 2) m, fragment_areas (c,) m^2, main_body_label, work_shares() and
    run["energy_j_per_m"], and case {rock, ambient_pressure_pa, depth_m, engage_distance_m}.
    Returns the paths written, in the order above.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    snap = r.snapshots[-1]
    wet = snap.pore_pressure is not None
    paths = []
    for name, draw in _RUN_FIGURES.items():
        skipped = (name == "pore_pressure" and not wet) or (name == "boundary" and (not wet or snap.boundary is None))
        if skipped:
            # An earlier, wet result's figure there would pass for this one's.
            (out / f"{name}.png").unlink(missing_ok=True)
            continue
        paths.append(_save(draw(r), out / f"{name}.png"))
    return paths


def remove_figures(out_dir) -> None:
    """Remove from ``out_dir`` every figure `save_figures` writes (an earlier result's, which would
    pass for those of a result saved there without figures); nothing else there is touched."""
    for name in _RUN_FIGURES:
        (Path(out_dir) / f"{name}.png").unlink(missing_ok=True)
