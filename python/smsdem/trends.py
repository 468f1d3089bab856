"""Trend figures: what a set of cuts gives against the parameter they vary (the paper's Figs. 14,
16 and 19 against the water pressure; a sweep's against its cutting depth, speed, rake angle, ...),
one line per rock and value of whatever else varies, with error bars of the spread over packing
seeds where the rows carry it (`<key>_std`, as `mean_rows` makes them)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from .analysis import WORK_SINKS
from .case import PAPER_DEPTH, PAPER_DISTANCE, PAPER_HEIGHT, PAPER_WIDTH, Case
from .case_folder import same_value
from .cutting import CUTTING_DAMPING
from .pore_fluid import SEAWATER
from .plot import _TAB20, KN, MPA, THEORY_STYLES, WORK_SINK_LABELS, _figure, _save, fit_label, fit_line


@dataclass(frozen=True)
class Axis:
    """A trend figure's x axis: the rows' `key` (SI), its `name` in titles and file names, its
    `label`, the factor from SI to the label's unit, and whether it is logarithmic."""

    key: str
    name: str
    label: str
    scale: float = 1.0
    log: bool = False

    @property
    def unit(self) -> str:
        """The label's unit, the text of its closing parentheses; "" for a dimensionless axis."""
        return self.label[self.label.rfind("(") + 1:-1] if self.label.endswith(")") else ""


PRESSURE = Axis("ambient_pressure_pa", "pressure", "ambient pressure (MPa)", MPA)

#: The figures `draw` writes, as <stem>_vs_<axis name>.png.
STEMS = ("crack_ratio", "force", "specific_energy", "work_shares")

#: What a sweep's trends may run along, by the case field each stands for, in the order they are
#: chosen (`along_what_varies`). The rake angle stands for the inclination; a tip angle varied
#: with it draws a line of its own.
SWEEP_AXES = {
    "pressure": PRESSURE,
    "depth": Axis("depth_m", "depth", "cutting depth (mm)", 1e3),
    "speed": Axis("speed_m_per_s", "speed", "cutting speed (m/s)"),
    "inclination": Axis("rake_angle_deg", "rake_angle", "rake angle (deg)"),
    "tip_angle": Axis("tip_angle_deg", "tip_angle", "tip angle (deg)"),
    "tool_friction": Axis("tool_friction", "tool_friction", "tool friction coefficient"),
    "damping": Axis("damping", "damping", "local damping"),
    "permeability": Axis("permeability_m2", "permeability", "permeability (m$^2$)", log=True),
    "height": Axis("height_m", "height", "block height (mm)", 1e3),
    "width": Axis("width_m", "width", "block width (mm)", 1e3),
    "scale": Axis("scale", "scale", "geometry scale"),
}
#: The case fields that change its numbers (not the threads, not the snapshots' spacing): those
#: the trend figures tell apart, in Case's order.
_CASE_FIELDS = [k for k in Case.__dataclass_fields__ if k not in ("threads", "snapshot_interval")]
#: How a line's label shows a case field: its unit and the factor to it from SI.
_SHOWN = {"pressure": ("MPa", MPA), "depth": ("mm", 1e3), "distance": ("mm", 1e3), "width": ("mm", 1e3),
          "height": ("mm", 1e3), "speed": ("m/s", 1.0), "tip_angle": ("deg", 1.0), "inclination": ("deg", 1.0),
          "permeability": ("m^2", 1.0)}

#: The summary values averaged over packing seeds in the trend figures and the paper's report.
AVERAGED = ("mean_force_n_per_m", "mean_peak_force_n_per_m", "specific_energy_j_per_m3", "specific_energy_groove_j_per_m3",
            "cracks_tensile", "cracks_shear",
            "tensile_shear_ratio", "fragments", "fragments_of_one_grain", "fragment_area_d50_m2",
            "theory_nishimatsu_n_per_m", "theory_evans_n_per_m", *(f"work_share_{k}" for k in WORK_SINKS))


def mean_rows(rows, x: str = "ambient_pressure_pa") -> list[dict]:
    """One row per rock (or line) and value of `x`: each AVERAGED value's mean over the seeds
    (None where a seed has none), with its sample standard deviation under <key>_std, the seeds
    under "seeds" and how many of them the first touch broke under "broken_by_first_touch"."""
    groups: dict = {}
    for r in rows:
        groups.setdefault((r["rock"], r[x]), []).append(r)
    means = []
    for (rock, value), group in groups.items():
        row = {"rock": rock, x: value, "seeds": [r.get("seed") for r in group], "folder": group[0]["folder"],
               "broken_by_first_touch": sum(map(broken_by_first_touch, group))}
        for key in AVERAGED:
            values = [r.get(key) for r in group]  # a summary saved before a value was added has none
            missing = any(v is None for v in values)
            row[key] = None if missing else float(np.mean(values))
            row[f"{key}_std"] = None if missing or len(values) < 2 else float(np.std(values, ddof=1))
        means.append(row)
    return means


def broken_by_first_touch(r: dict) -> bool:
    """Whether run `r` (a sweep row, or a summary) had its block cracked more than halfway down by
    the tool's first touch before the cut engaged (startup_crack_depth_m against the block's
    height_m): the forces that follow are a broken block's, not the intact rock's
    (benchmarks/RESULTS.md, "The first touch cracks the block")."""
    case = r.get("case")  # a summary's description of its case; a sweep row's is its folder's name
    height = r.get("height_m", case.get("height_m") if isinstance(case, dict) else None)
    depth = r.get("startup_crack_depth_m")
    return depth is not None and height is not None and float(depth) > 0.5 * float(height)


#: What a case field left out (None) stands for in a sweep row `r`.
_DEFAULTS = {"permeability": lambda r: SEAWATER.permeability, "damping": lambda r: CUTTING_DAMPING,
             "width": lambda r: PAPER_WIDTH * r["scale"], "height": lambda r: PAPER_HEIGHT * r["scale"]}


def _value(r: dict, key: str):
    """Case field `key` of sweep row `r`, or what it stands for where it was left out."""
    return _DEFAULTS[key](r) if r[key] is None and key in _DEFAULTS else r[key]


def _along(r: dict) -> dict:
    """The axes' columns of a sweep row (SI)."""
    # The rake angle, block size and permeability are sweep.csv's own columns (sweep_rows.row).
    return {"ambient_pressure_pa": r["pressure"], "depth_m": r["depth"], "speed_m_per_s": r["speed"],
            "tip_angle_deg": r["tip_angle"], "tool_friction": r["tool_friction"], "scale": r["scale"],
            "damping": _value(r, "damping")}


def _identity(r: dict) -> dict:
    """What tells a sweep row's case apart, by case field: floats to 12 digits (text), and a depth,
    distance and block size that follow the scale (the defaults) as "the scale's", so that a sweep
    of the scale varies the scale alone."""
    out = {k: f"{r[k]:.12g}" if isinstance(r[k], float) else repr(r[k]) for k in _CASE_FIELDS}
    for key, paper in (("depth", PAPER_DEPTH), ("distance", PAPER_DISTANCE), ("width", PAPER_WIDTH),
                       ("height", PAPER_HEIGHT)):
        if r[key] is None or same_value(r[key], float(f"{paper * r['scale']:.12g}")):
            out[key] = "the scale's"
    return out


def _shown(key: str, r: dict) -> str:
    """The case field `key` of sweep row `r` in a line's label, e.g. "speed 0.5 m/s", "depth 3 mm";
    a default left out (None) as the value it stands for."""
    value, words = _value(r, key), key.replace("_", " ")
    if key in _SHOWN and isinstance(value, float):
        unit, factor = _SHOWN[key]
        return f"{words} {value * factor:g} {unit}"
    return f"{words} {value:g}" if isinstance(value, float) else f"{words} {value}"


def check_along(along: str | None) -> str | None:
    """`along`, a key of SWEEP_AXES, or None (the first the cases vary). An axis's name in its
    figures' files is taken for its field: "rake_angle" (force_vs_rake_angle.png) for inclination."""
    named = {a.name: k for k, a in SWEEP_AXES.items()}
    along = named.get(along, along) if isinstance(along, str) else along
    if along is not None and (not isinstance(along, str) or along not in SWEEP_AXES):
        raise ValueError(f"along: one of {', '.join(SWEEP_AXES)} (a case field; rake_angle for inclination), or none "
                         f"for the first the cases vary; got {along!r}")
    return along


def along_what_varies(rows, along: str | None = None) -> tuple[Axis | None, list[dict]]:
    """The axis of a sweep's trends and its finished cases (SweepResult.rows: the parameters of
    each case as Case holds them) as means over their packing seeds, one row per line and value
    along it. The axis is the case field `along` (a key of SWEEP_AXES) or, without it, the first of
    SWEEP_AXES that the finished cases vary; None if they do not vary it (no rows). The line
    ("rock" of each row) is the rock and every other field they vary besides the seed, e.g.
    "black, speed 0.5 m/s"."""
    along = check_along(along)
    done = [r for r in rows if r["status"] == "done"]
    identities = [_identity(r) for r in done]
    varies = [k for k in _CASE_FIELDS if len({i[k] for i in identities}) > 1]
    field = next((k for k in SWEEP_AXES if k in varies and along in (None, k)), None)
    if field is None:
        return None, []
    axis, apart = SWEEP_AXES[field], [k for k in varies if k not in {"rock", "seed", field}]

    def line(r):
        return ", ".join([str(r["rock"]), *(_shown(k, r) for k in apart)])

    return axis, mean_rows([{**r, **_along(r), "rock": line(r), "folder": r["case"]} for r in done], axis.key)


def _by_line(rows, x: Axis):
    """{line: rows sorted along `x`}, lines (each row's "rock") in first-seen order."""
    groups: dict[str, list[dict]] = {}
    for row in rows:
        groups.setdefault(str(row["rock"]), []).append(row)
    return {k: sorted(v, key=lambda row: float(row[x.key])) for k, v in groups.items()}


def _column(rows, key, scale=1.0) -> np.ndarray:
    return np.array([float(row[key]) if row.get(key) is not None else np.nan for row in rows]) * scale


def _spread(rows, key, scale=1.0) -> np.ndarray | None:
    """The sample standard deviations over packing seeds (`key`_std) for error bars; None where
    the rows have none."""
    if not any(row.get(f"{key}_std") is not None for row in rows):
        return None
    return np.nan_to_num(_column(rows, f"{key}_std", scale))


def _axes(title: str, ylabel: str, x: Axis):
    fig, ax = _figure((6.5, 4.5))
    ax.set_xlabel(x.label)
    ax.set_ylabel(ylabel)
    ax.set_title(f"{title} vs {x.name.replace('_', ' ')}")
    if x.log:
        ax.set_xscale("log")
    return fig, ax


def _legend(fig, ax, fontsize=8) -> None:
    """In the axes while it is short; beside them once it would hide the points (several lines),
    the figure widened by the legend's width so that the axes keep theirs."""
    labels = ax.get_legend_handles_labels()[1]
    if len(labels) <= 6:
        ax.legend(fontsize=fontsize)
    else:
        # About 0.55 em a character, and room for the handles.
        fig.set_figwidth(fig.get_figwidth() + 0.55 * fontsize / 72 * max(map(len, labels)) + 0.6)
        fig.legend(loc="outside right upper", fontsize=fontsize)


def crack_ratio_figure(rows, x: Axis = PRESSURE) -> Figure:
    """Tensile/shear crack ratio against `x`, one line per rock (paper Fig. 14). A run with no
    shear cracks has no ratio: a gap in the line, which its legend entry names ("no shear crack
    at 0 MPa")."""
    fig, ax = _axes("Tensile / shear crack ratio", "tensile / shear cracks", x)
    for rock, rs in _by_line(rows, x).items():
        t, s = _column(rs, "cracks_tensile"), _column(rs, "cracks_shear")
        ratio = np.divide(t, s, out=np.full_like(t, np.nan), where=s > 0)
        p = _column(rs, x.key, x.scale)
        gaps = [f"{v:g}" for v in p[(s == 0) & np.isfinite(p)]]
        where = f" (no shear crack at {', '.join(gaps)}{' ' + x.unit if x.unit else ''})" if gaps else ""
        ax.plot(p, ratio, "o-", label=rock + where)
    _legend(fig, ax)
    return fig


def force_trend_figure(rows, x: Axis = PRESSURE) -> Figure:
    """Mean force and mean peak force (kN/m) against `x` per rock, each with a dashed
    least-squares line whose equation "y = a x + b" is its legend entry (paper Fig. 16; none on a
    logarithmic axis, nor through fewer than three values); error bars of one standard deviation
    over the packing seeds where the rows carry them; and, where they carry cutting theory for their tool in the dry rock
    (theory_nishimatsu_n_per_m, theory_evans_n_per_m), those as dotted and dash-dotted lines in
    each line's colour, left out of the axis' range (Evans's, with the tool's friction, may lie far
    above the forces: its legend entry then gives its range). A point whose runs' first touch
    cracked the block more than halfway down (any of its seeds: the rows' broken_by_first_touch) is
    hollow, its forces a broken block's, and the legend says so."""
    fig, ax = _axes("Cutting force", "force (kN/m)", x)
    lines = _by_line(rows, x)
    broken_said = False
    for k, (rock, rs) in enumerate(lines.items()):
        p = _column(rs, x.key, x.scale)
        # Means carry it (mean_rows); rows of single runs are judged here.
        broken = np.array([bool(r["broken_by_first_touch"] if "broken_by_first_touch" in r else broken_by_first_touch(r))
                           for r in rs])
        for key, name, marker, shade in (("mean_force_n_per_m", "mean force", "o", 0),
                                         ("mean_peak_force_n_per_m", "mean peak force", "s", 1)):
            colour = _TAB20[(2 * k + shade) % len(_TAB20)]
            f = _column(rs, key, KN)
            ax.errorbar(p, f, yerr=_spread(rs, key, KN), fmt=marker, color=colour, capsize=3, label=f"{rock}, {name}")
            if broken.any():
                label = None if broken_said else "hollow: the first touch cracked the block over halfway down"
                ax.plot(p[broken], f[broken], marker, ls="none", mfc="white", color=colour, zorder=3, label=label)
                broken_said = True
            a, b = fit_line(p, f)
            # Two points fit any line: a fit says something from three.
            if np.isfinite(a) and not x.log and len(np.unique(p[np.isfinite(p) & np.isfinite(f)])) >= 3:
                xs = np.array([np.nanmin(p), np.nanmax(p)])
                # Which line the fit is of, and its units: the colour alone does not say.
                units = f"kN/m, x in {x.unit}" if x.unit else "kN/m"
                ax.plot(xs, a * xs + b, "--", color=colour, lw=1, label=f"{rock}, {name} fit: {fit_label(a, b)} ({units})")
    forces = ax.get_ylim()
    for k, (rock, rs) in enumerate(lines.items()):
        for name, style in THEORY_STYLES.items():
            theory = _column(rs, f"theory_{name}_n_per_m", KN)
            if np.isfinite(theory).any():
                lo, hi = np.nanmin(theory), np.nanmax(theory)
                span = f"{lo:.0f}" if f"{lo:.0f}" == f"{hi:.0f}" else f"{lo:.0f}-{hi:.0f}"
                above = f" {span} kN/m, above the axis" if lo > forces[1] else ""
                # A line of one case is a point: a dash marks it where a line would draw nothing.
                alone = "_" if np.isfinite(theory).sum() == 1 else None
                ax.plot(_column(rs, x.key, x.scale), theory, style, color=_TAB20[(2 * k) % len(_TAB20)], lw=1,
                        marker=alone, ms=12, label=f"{rock}, {name.capitalize()} (dry){above}")
    ax.set_ylim(min(forces[0], 0.0), forces[1])  # from 0: the forces' size against the theory's
    _legend(fig, ax, fontsize=7)
    return fig


def specific_energy_figure(rows, x: Axis = PRESSURE) -> Figure:
    """Specific energy (MJ/m^3) against `x`, one line per rock (paper Fig. 19: the work per chip
    area) and, dashed in its colour, per the groove's area (where the rows carry it), with error
    bars of one standard deviation over the packing seeds where the rows carry them."""
    fig, ax = _axes("Specific energy", "specific energy (MJ/m$^3$)", x)
    key, groove = "specific_energy_j_per_m3", "specific_energy_groove_j_per_m3"
    for rock, rs in _by_line(rows, x).items():
        line = ax.errorbar(_column(rs, x.key, x.scale), _column(rs, key, MPA), yerr=_spread(rs, key, MPA), fmt="o-",
                           capsize=3, label=f"{rock}, per chip area")
        if any(r.get(groove) is not None for r in rs):  # a summary saved before it was added has none
            ax.errorbar(_column(rs, x.key, x.scale), _column(rs, groove, MPA), yerr=_spread(rs, groove, MPA), fmt="s--",
                        capsize=3, color=line[0].get_color(), label=f"{rock}, per groove (depth x advance)")
    _legend(fig, ax)
    return fig


#: One line style per rock (or line) in the work shares' figure, whose colours are the sinks'.
_LINE_STYLES = ("o-", "s--", "^:", "D-.")


def work_shares_figure(rows, x: Axis = PRESSURE) -> Figure:
    """Where the tool's work went against `x`: each sink's share of it (%, the rows'
    work_share_<sink>: local damping, friction, bonds breaking, the pore water, stored), one colour
    per sink and one line style per rock, with error bars of one standard deviation over the
    packing seeds where the rows carry them. Rows without any (a table written before the shares
    were reported) draw none: the figure says so."""
    fig, ax = _axes("Where the tool's work went", "share of the tool's work (%)", x)
    if not any(r.get(f"work_share_{sink}") is not None for r in rows for sink in WORK_SINKS):
        ax.text(0.5, 0.5, "the runs' summaries give no work shares", ha="center", va="center", transform=ax.transAxes)
        return fig
    for k, (rock, rs) in enumerate(_by_line(rows, x).items()):
        for c, sink in enumerate(WORK_SINKS):
            key = f"work_share_{sink}"
            if any(r.get(key) is not None for r in rs):
                ax.errorbar(_column(rs, x.key, x.scale), _column(rs, key, 100.0), yerr=_spread(rs, key, 100.0),
                            fmt=_LINE_STYLES[k % len(_LINE_STYLES)], color=_TAB20[(2 * c) % len(_TAB20)], capsize=3,
                            label=f"{rock}, {WORK_SINK_LABELS[sink]}")
    _legend(fig, ax)
    return fig


_FIGURES = dict(zip(STEMS, (crack_ratio_figure, force_trend_figure, specific_energy_figure, work_shares_figure)))


def draw(rows, out_dir, x: Axis = PRESSURE) -> list[Path]:
    """Write the trend figures against `x` into ``out_dir``: crack_ratio_vs_<x>.png,
    force_vs_<x>.png, specific_energy_vs_<x>.png and work_shares_vs_<x>.png (150 dpi). ``rows``
    are dicts with rock (the line), x.key, mean_force_n_per_m, mean_peak_force_n_per_m,
    specific_energy_j_per_m3, cracks_tensile, cracks_shear and work_share_<sink> (SI). Returns the
    paths written."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return [_save(figure(rows, x), out / f"{stem}_vs_{x.name}.png") for stem, figure in _FIGURES.items()]


def remove(out_dir, axes) -> None:
    """Remove from ``out_dir`` the trend figures against each of `axes` (an earlier run's, which
    would pass for this one's); nothing else there is touched."""
    for x in axes:
        for stem in STEMS:
            (Path(out_dir) / f"{stem}_vs_{x.name}.png").unlink(missing_ok=True)
