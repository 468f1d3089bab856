"""Figures of a cutting run (smsdem.plot) drawn from a synthetic result; no simulation needed."""

import dataclasses
from types import SimpleNamespace

import numpy as np
import pytest

from smsdem import analysis, plot
from smsdem.cutting import Snapshot

RUN_FIGURES = ["force_history", "cracks", "cumulative_cracks", "fragment_sizes", "pore_pressure",
               "boundary", "chips", "work_budget"]
CRACK_DTYPE = [("time", "f8"), ("step", "i8"), ("x", "f8"), ("y", "f8"), ("mode", "U7"),
               ("i", "i8"), ("j", "i8"), ("nx", "f8"), ("ny", "f8")]


def synthetic_result(*, wet=True, n_cracks=(4, 3), chips=True):
    """A 20 x 10 block of 0.5 mm disks (200 particles), a wedge at its top-left, a saw-tooth Fx."""
    rad = 0.5e-3
    cols, rows = 20, 10
    gx, gy = np.meshgrid(np.arange(cols), np.arange(rows))
    x = np.column_stack([(2 * gx + (gy % 2)).ravel() * rad, (np.sqrt(3) * gy).ravel() * rad])
    n = len(x)
    radii = np.full(n, rad)
    top = x[:, 1].max()

    t = np.linspace(0.0, 0.1, 401)
    d = 0.1 * t  # 0.1 m/s -> 10 mm
    fx = 500.0 + 1000.0 * ((d * 1e3) % 2.0) / 2.0  # N/m, a saw-tooth of 2 mm period
    fy = 0.3 * fx
    peaks = np.flatnonzero(np.diff(fx) < 0)

    nt, ns = n_cracks
    cr = np.zeros(nt + ns, dtype=CRACK_DTYPE)
    cr["time"] = np.linspace(0.01, 0.09, nt + ns)
    cr["step"] = np.arange(nt + ns) * 100
    cr["mode"] = ["tensile"] * nt + ["shear"] * ns
    cr["i"] = np.arange(nt + ns) + 150
    cr["j"] = cr["i"] + 1
    cr["x"] = 0.5 * (x[cr["i"], 0] + x[cr["j"], 0])
    cr["y"] = 0.5 * (x[cr["i"], 1] + x[cr["j"], 1])
    cr["nx"], cr["ny"] = 1.0, 0.0

    fragment = np.zeros(n, dtype=int)
    areas = np.array([])
    if chips:
        upper_right = np.flatnonzero((x[:, 1] > top - 2 * rad) & (x[:, 0] > 0.01))
        for k, group in enumerate(np.array_split(upper_right, 3), start=1):
            fragment[group] = k
        areas = np.array([np.pi * rad**2 * (fragment == k).sum() for k in (1, 2, 3)])

    cutter = np.array([[4e-3, top - 1e-3], [8e-3, top - 1e-3], [8e-3, top + 5e-3], [2e-3, top + 5e-3]])
    snap = Snapshot(
        time=t[-1], distance=d[-1], positions=x, velocities=np.zeros_like(x),
        pore_pressure=(20e6 * x[:, 1] / top - 5e6) if wet else None,
        boundary=(x[:, 1] > top - rad) if wet else None,
        fragment=fragment, bond_intact=np.ones(n - 1, dtype=bool), cutter=cutter)
    r = SimpleNamespace(
        time=t, distance=d, tool_force=np.column_stack([fx, fy]), peaks=peaks,
        mean_force=float(fx.mean()), mean_peak_force=float(fx[peaks].mean()) if peaks.size else float("nan"),
        cracks=cr, radii=radii, initial_positions=x.copy(), soft=np.zeros(n, bool), fixed=x[:, 1] == 0.0,
        snapshots=[snap], bond_pairs=np.column_stack([np.arange(n - 1), np.arange(1, n)]),
        fragment_areas=areas, main_body_label=0,
        # A wet cut's ledger: the tool's 100 J/m went mostly to friction and the pore water.
        run={"energy_j_per_m": {"kinetic": 0.5, "strain_contact": 1.0, "strain_bond": 0.5, "damping": 20.0,
                                "friction": 50.0, "bond_break": 3.0, "boundary_work": 100.0, "fluid_work": -25.0,
                                "balance": 0.0}},
        case={"rock": "black", "ambient_pressure_pa": 20e6, "speed_m_per_s": 0.1, "depth_m": 2e-3,
              "engage_distance_m": 3e-3})
    r.on_chips = lambda k=-1: analysis.on_chips(r.snapshots[k].fragment, r.fixed)  # as Result's
    r.work_shares = lambda: analysis.work_shares(r.run["energy_j_per_m"])
    return r


def assert_pngs(paths, names):
    assert [p.name for p in paths] == [f"{name}.png" for name in names]
    for p in paths:
        data = p.read_bytes()
        assert data.startswith(b"\x89PNG"), p
        assert len(data) > 5000, p


def test_save_figures_writes_all_eight(tmp_path):
    out = tmp_path / "figs" / "nested"
    paths = plot.save_figures(synthetic_result(), out)
    assert_pngs(paths, RUN_FIGURES)
    assert sorted(p.name for p in out.iterdir()) == sorted(f"{n}.png" for n in RUN_FIGURES)


def test_every_figure_draws_into_a_grid_of_axes_it_is_given():
    # A notebook's plt.subplots grid: each figure fills its own Axes of the one figure.
    from matplotlib.figure import Figure

    r = synthetic_result()
    draw = [plot.force_history, plot.cracks, plot.cumulative_cracks, plot.fragment_sizes, plot.pore_pressure,
            plot.boundary, plot.chips, plot.work_budget]
    grid = Figure(figsize=(14, 10))
    axes = grid.subplots(3, 3).ravel()
    for f, ax in zip(draw, axes):
        assert f(r, ax=ax) is grid
        assert ax.has_data(), f.__name__
    assert not any(a.has_data() for a in axes[len(draw):])


def test_dry_run_skips_the_fluid_figures(tmp_path):
    paths = plot.save_figures(synthetic_result(wet=False), tmp_path)
    assert_pngs(paths, [n for n in RUN_FIGURES if n not in ("pore_pressure", "boundary")])
    with pytest.raises(ValueError, match="dry"):
        plot.pore_pressure(synthetic_result(wet=False))


def test_no_chips_and_no_cracks_do_not_crash(tmp_path):
    r = synthetic_result(n_cracks=(0, 0), chips=False)
    r.cracks = np.zeros(0, dtype=CRACK_DTYPE)
    r.peaks = np.array([], dtype=int)
    r.mean_peak_force = float("nan")
    assert_pngs(plot.save_figures(r, tmp_path), RUN_FIGURES)
    texts = [t.get_text() for t in plot.fragment_sizes(r).axes[0].texts]
    assert "no chips" in texts


def test_titles_legends_and_units():
    r = synthetic_result()
    fig = plot.cracks(r)
    ax = fig.axes[0]
    assert "black, 20 MPa" in ax.get_title()
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["tensile (4)", "shear (3)"]
    assert ax.get_xlabel() == "x (mm)"
    fh = plot.force_history(r).axes[0]
    assert fh.get_ylabel() == "force (kN/m)" and fh.get_xlabel() == "cut distance (mm)"
    # Force lines are in kN/m: the saw-tooth tops out just under 1.5 kN/m.
    assert fh.get_lines()[0].get_ydata().max() == pytest.approx(1.5, abs=0.02)
    # Cutting theory for the tool: in the legend, its values; the axis stays the forces'.
    r.case["cutting_theory_n_per_m"] = {"nishimatsu": 1.2e3, "evans": 40e3}
    fh = plot.force_history(r).axes[0]
    texts = [t.get_text() for t in fh.get_legend().get_texts()]
    assert "Nishimatsu, dry rock 1.20 kN/m" in texts and "Evans, dry rock 40.00 kN/m" in texts
    assert fh.get_ylim()[1] < 2.0
    # Each legend entry draws unlike the others: the engagement's dotted line is not Nishimatsu's.
    styles = [(li.get_color(), li.get_linestyle(), li.get_marker()) for li in fh.get_lines() if not li.get_label().startswith("_")]
    assert len(set(styles)) == len(styles), styles


@pytest.mark.parametrize("figure", [plot.force_history, plot.cumulative_cracks])
def test_the_force_and_crack_histories_mark_where_the_averaged_cut_begins(figure):
    ax = figure(synthetic_result()).axes[0]
    line = next(li for li in ax.get_lines() if li.get_label().startswith("engaged from"))
    assert line.get_label() == "engaged from 3.0 mm" and list(line.get_xdata()) == [3.0, 3.0]


def test_a_grain_flung_far_leaves_the_block_in_view_and_is_counted():
    r = synthetic_result()
    snap = r.snapshots[-1]
    flung = int(np.flatnonzero(snap.fragment == 1)[0])
    snap.fragment[flung] = 4  # a chip of its own, 1 m above the 20 x 9 mm block
    snap.positions[flung] = (0.005, 1.0)
    for figure in (plot.cracks, plot.chips, plot.boundary):
        ax = figure(r).axes[0]
        assert ax.get_ylim()[1] < 20 and ax.get_xlim()[1] < 25, figure.__name__  # mm
    assert plot.chips(r).axes[0].get_title().startswith("Chips (4, 1 flung out of view) ")
    assert plot.chips(synthetic_result()).axes[0].get_title().startswith("Chips (3) ")


def test_cumulative_cracks_reach_the_totals():
    ax = plot.cumulative_cracks(synthetic_result()).axes[0]
    finals = {line.get_label().split()[0]: line.get_ydata()[-1] for line in ax.get_lines()
              if not line.get_label().startswith("engaged")}
    assert finals == {"tensile": 4, "shear": 3, "total": 7}


def test_pore_pressure_zooms_on_the_tool_tip():
    r = synthetic_result()
    ax = plot.pore_pressure(r).axes[0]
    tip = r.snapshots[-1].tip * 1e3  # mm
    half = 3 * r.case["depth_m"] * 1e3
    assert ax.get_xlim() == pytest.approx((tip[0] - half, tip[0] + half))
    assert ax.get_ylim() == pytest.approx((tip[1] - half, tip[1] + half))


def test_the_state_figures_draw_the_snapshot_asked_for():
    r = synthetic_result()
    start = r.snapshots[0]
    r.snapshots = [dataclasses.replace(start, distance=0.0, fragment=np.zeros_like(start.fragment)), start]
    for draw in (plot.pore_pressure, plot.boundary, plot.chips):
        assert "at 10.0 mm of cut" in draw(r).axes[0].get_title(), draw.__name__
        assert "at 0.0 mm of cut" in draw(r, snapshot=0).axes[0].get_title(), draw.__name__
    assert plot.chips(r, snapshot=0).axes[0].get_title().startswith("Chips (0)")


def test_particles_draws_one_s_own_values_of_the_snapshot_asked_for():
    r = synthetic_result()
    speed = np.hypot(*r.snapshots[-1].velocities.T) + np.arange(len(r.radii))
    fig = plot.particles(r, speed, label="speed (m/s)", snapshot=-1)
    coll = fig.axes[0].collections[0]
    assert np.array_equal(coll.get_array(), speed), "every particle in view, in order"
    assert fig.axes[1].get_ylabel() == "speed (m/s)" and "at 10.0 mm of cut" in fig.axes[0].get_title()
    assert len(plot.particles(r).axes) == 1, "grey, without a colorbar"
    with pytest.raises(ValueError, match=r"^values: expected shape \(200,\), got \(3,\)"):
        plot.particles(r, [1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"^values: expected an array of 200 values"):
        plot.particles(r, ["fast"] * 200)
    with pytest.raises(ValueError, match=r"^snapshot: one of the 1 snapshots, 0 to 0 \(or -1 for the last\), got 5"):
        plot.particles(r, snapshot=5)


def test_chips_colours_main_body_grey():
    r = synthetic_result()
    coll = plot.chips(r).axes[0].collections[0]
    faces = coll.get_facecolors()
    main = r.snapshots[-1].fragment == 0
    assert np.allclose(faces[main, :3], 0.85)
    assert len({tuple(c) for c in faces[~main]}) == 3


def test_a_torn_stretch_of_the_fixed_base_is_grey_and_not_counted_as_a_chip():
    r = synthetic_result()
    snap = r.snapshots[-1]
    assert np.array_equal(r.fixed, snap.positions[:, 1] == 0.0), "the bottom row is fixed"
    torn = r.fixed & (snap.positions[:, 0] < 0.005)
    snap.fragment[torn] = 9  # a stretch of it torn from the main body, with no chip's count
    fig = plot.chips(r)
    faces = fig.axes[0].collections[0].get_facecolors()
    assert np.allclose(faces[torn, :3], 0.85)
    assert fig.axes[0].get_title().startswith("Chips (3) ")


def test_fit_label_and_degenerate_fits():
    assert plot.fit_label(-0.5, -2.0) == "y = -0.50x - 2.00"
    assert np.isnan(plot.fit_line([1.0], [2.0])[0])
    assert plot.fit_line([0, 1, 2, np.nan], [1, 3, 5, 9]) == pytest.approx((2.0, 1.0))


def test_the_work_budget_shows_each_sink_s_energy_and_share():
    r = synthetic_result()
    ax = plot.work_budget(r).axes[0]
    # The bars are in kJ/m: the pore water took 25 of the tool's 100 J/m, 25 %.
    widths = {label.get_text(): bar.get_width() for label, bar in zip(ax.get_yticklabels(), ax.patches)}
    assert widths["pore water (grains' work on it)"] == pytest.approx(0.025)
    assert widths["friction (contacts, tool)"] == pytest.approx(0.050)
    shares = [t.get_text().strip() for t in ax.texts]
    assert shares == ["20.0%", "50.0%", "3.0%", "25.0%", "2.0%"]
    assert "of the 0.1 kJ/m done on the rock" in ax.get_xlabel()
    r.run = {"energy_j_per_m": {"boundary_work": 0.0}}
    assert [t.get_text() for t in plot.work_budget(r).axes[0].texts] == ["no work done on the rock"]


def test_the_chip_sizes_cumulative_by_area_crosses_a_half_at_the_d50():
    from smsdem import analysis

    r = synthetic_result()
    by_number, by_area = plot.fragment_sizes(r).axes[1].get_lines()
    areas = np.sort(np.asarray(r.fragment_areas)) * 1e6  # mm^2
    assert by_number.get_label() == "by number" and by_area.get_label().startswith("by area")
    x, y = by_area.get_data()
    # The first chip size at which half the removed area lies in chips no larger: the summary's d50.
    assert x[np.argmax(y >= 0.5)] == pytest.approx(analysis.area_d50(r.fragment_areas) * 1e6)
    assert y[-1] == pytest.approx(1.0) and list(x[1:]) == pytest.approx(list(areas))
