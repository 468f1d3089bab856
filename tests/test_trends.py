"""Trend figures: the paper's against the water pressure, and a sweep's against what its cases vary,
one line per rock and value of whatever else varies, averaged over packing seeds."""

import dataclasses
import itertools
import re

import numpy as np
import pytest

from smsdem import trends
from smsdem.case import Case
from smsdem.sweep_rows import row as sweep_row
from smsdem.sweeps import case_name, trend_figures
from smsdem.trends import AVERAGED, along_what_varies, check_along


def small(pressure=0.0, **kw):
    return Case(rock="black", pressure=pressure, scale=0.05, distance=0.002, threads=1, backend="cpu", **kw)


def swept(case, value, status="done"):
    """A sweep.csv row of `case` whose summary numbers are all `value`."""
    return sweep_row(case_name(case), case, status, 1, None if status == "done" else "it broke",
                {key: value for key in AVERAGED} if status == "done" else None)


def sweep_rows(zero_shear=False):
    rows = []
    for rock, (a, b) in {"black": (1.43, 58.7), "white": (0.8, 30.0)}.items():
        for p in (0.0, 5.0, 10.0, 20.0):
            rows.append({"rock": rock, "ambient_pressure_pa": p * 1e6,
                         "mean_force_n_per_m": (a * p + b) * 1e3,
                         "mean_peak_force_n_per_m": (2 * a * p + b + 10) * 1e3,
                         "specific_energy_j_per_m3": (3 + 0.1 * p) * 1e6,
                         "cracks_tensile": 100 - 2 * p, "cracks_shear": 0 if zero_shear and p == 0 else 10 + p,
                         # The pore water takes a growing share of the work, the damping a falling one.
                         "work_share_damping": 0.6 - 0.02 * p, "work_share_friction": 0.3, "work_share_bond_break": 0.02,
                         "work_share_pore_water": 0.02 * p, "work_share_stored": 0.08})
    return rows


def test_the_pressure_trends_are_four_files_with_line_fits(tmp_path):
    paths = trends.draw(sweep_rows(), tmp_path / "sweep")
    assert [p.name for p in paths] == ["crack_ratio_vs_pressure.png", "force_vs_pressure.png",
                                       "specific_energy_vs_pressure.png", "work_shares_vs_pressure.png"]
    for p in paths:
        assert p.read_bytes().startswith(b"\x89PNG") and p.stat().st_size > 5000
    fig = trends.force_trend_figure(sweep_rows())
    # Eight entries (two rocks) go beside the axes, where they hide no point; one rock's four stay in them.
    assert fig.axes[0].get_legend() is None and len(fig.legends) == 1
    one_rock = trends.force_trend_figure([r for r in sweep_rows() if r["rock"] == "black"])
    assert not one_rock.legends and len(one_rock.axes[0].get_legend().get_texts()) == 4
    texts = [t.get_text() for t in fig.legends[0].get_texts()]
    # Each fit says which line it is of, and its units.
    assert "black, mean force fit: y = 1.43x + 58.70 (kN/m, x in MPa)" in texts
    assert "black, mean peak force fit: y = 2.86x + 68.70 (kN/m, x in MPa)" in texts
    assert "white, mean force fit: y = 0.80x + 30.00 (kN/m, x in MPa)" in texts
    fits = [tuple(map(float, m.groups())) for t in texts if (m := re.search(r"fit: y = (\S+)x \+ (\S+) ", t))]
    assert len(fits) == 4


def test_a_sweep_row_has_the_work_shares_of_a_summary_saved_before_it_gave_them_and_the_damping_run():
    # An older summary has the energy ledger alone: its row's shares come from it.
    ledger = {"kinetic": 1.0, "strain_contact": 0.0, "strain_bond": 0.0, "damping": 60.0, "friction": 30.0,
              "bond_break": 2.0, "boundary_work": 100.0, "fluid_work": -7.0, "balance": 0.0}
    old = sweep_row("a", small(), "done", 1, None, {"energy_j_per_m": ledger})
    assert (old["work_share_damping"], old["work_share_pore_water"]) == pytest.approx((0.6, 0.07))
    assert "tool_work_shares" not in sweep_row("b", small(), "failed", 1, "it broke", None), "a column per share"
    assert old["local_damping"] == 0.1 and sweep_row("c", small(damping=0.3), "done", 1, None, {})["local_damping"] == 0.3


def test_the_work_shares_are_a_line_per_sink_and_rock_in_percent():
    fig = trends.work_shares_figure(sweep_rows())
    lines = {bars.get_label(): bars.lines[0] for bars in fig.axes[0].containers}
    assert len(lines) == 10, "five sinks for each of two rocks"
    water = lines["black, pore water (grains' work on it)"]
    assert list(water.get_xdata()) == [0.0, 5.0, 10.0, 20.0] and list(water.get_ydata()) == pytest.approx([0, 10, 20, 40])
    damping, white = lines["black, local damping"], lines["white, local damping"]
    assert list(damping.get_color()) == list(white.get_color()) and damping.get_linestyle() != white.get_linestyle()
    old = [{k: v for k, v in r.items() if not k.startswith("work_share_")} for r in sweep_rows()]
    assert [t.get_text() for t in trends.work_shares_figure(old).axes[0].texts] == ["the runs' summaries give no work shares"]


def test_the_trend_figures_draw_the_spread_over_seeds_as_error_bars():
    rows = sweep_rows()
    ax = trends.force_trend_figure(rows).axes[0]
    assert not any(c.has_yerr for c in ax.containers), "one seed: no error bars"
    for row in rows:
        row["mean_force_n_per_m_std"], row["specific_energy_j_per_m3_std"] = 2e3, 0.5e6
    ax = trends.force_trend_figure(rows).axes[0]
    bars = [c for c in ax.containers if c.has_yerr]
    assert len(bars) == 2, "the mean force of each rock; the mean peak force has no spread"
    segments = bars[0].lines[2][0].get_segments()
    assert [seg[1][1] - seg[0][1] for seg in segments] == pytest.approx([4.0] * 4), "+- 2 kN/m"
    se = trends.specific_energy_figure(rows).axes[0]
    assert [seg[1][1] - seg[0][1] for seg in se.containers[0].lines[2][0].get_segments()] == pytest.approx([1.0] * 4)


def test_the_specific_energy_per_groove_is_drawn_dashed_beside_the_paper_s_where_the_rows_carry_it():
    rows = sweep_rows()
    ax = trends.specific_energy_figure(rows).axes[0]
    assert len(ax.get_lines()) == 2, "summaries from before the groove's: the paper's SE alone"
    for row in rows:
        row["specific_energy_groove_j_per_m3"] = 10 * row["specific_energy_j_per_m3"]
    fig = trends.specific_energy_figure(rows)
    lines = fig.axes[0].get_lines()
    assert [line.get_linestyle() for line in lines] == ["-", "--", "-", "--"]
    assert lines[1].get_color() == lines[0].get_color() and list(lines[1].get_ydata()) == pytest.approx([30, 35, 40, 50])
    labels = [t.get_text() for t in (fig.legends or [fig.axes[0].get_legend()])[0].get_texts()]
    assert labels == ["black, per chip area", "black, per groove (depth x advance)", "white, per chip area",
                      "white, per groove (depth x advance)"]


def test_zero_shear_cracks_give_nan_ratio(tmp_path):
    ax = trends.crack_ratio_figure(sweep_rows(zero_shear=True)).axes[0]
    black = ax.get_lines()[0].get_ydata()
    assert np.isnan(black[0]) and black[1] == pytest.approx(90 / 15)
    assert ax.get_legend_handles_labels()[1][0] == "black (no shear crack at 0 MPa)", "the gap named"
    assert len(trends.draw(sweep_rows(zero_shear=True), tmp_path)) == len(trends.STEMS)


def test_a_sweep_s_lines_are_the_rocks_and_what_else_varies_averaged_over_the_seeds():
    rows = []
    for rock, speed, pressure, seed in itertools.product(("black", "white"), (0.5, 1.0), (0.0, 10e6), (1, 2)):
        case = dataclasses.replace(small(pressure, speed=speed, seed=seed), rock=rock, threads=seed)
        rows.append(swept(case, 1e3 * (seed + pressure / 1e6 + 10 * speed) + (rock == "white")))
    rows.append(swept(small(20e6), None, status="failed"))  # a failed case draws no point
    axis, means = along_what_varies(rows)
    assert axis == trends.PRESSURE  # the pressure first, though the speed varies too
    means = {(m["rock"], m["ambient_pressure_pa"]): m for m in means}
    # Only the speed varies besides the rock, the pressure and the seed (the threads too, which
    # change no number).
    assert set(means) == {(f"{rock}, speed {speed:g} m/s", p) for rock in ("black", "white") for speed in (0.5, 1.0)
                          for p in (0.0, 10e6)}
    m = means[("white, speed 0.5 m/s", 10e6)]
    assert m["mean_force_n_per_m"] == 1e3 * (1.5 + 10 + 5) + 1 and m["seeds"] == [1, 2]
    assert m["mean_force_n_per_m_std"] == pytest.approx(1e3 / 2 ** 0.5)


def test_a_point_whose_block_the_first_touch_broke_is_drawn_hollow_and_said_to_be():
    rows = sweep_rows()
    for r in rows:  # the 24 mm blocks: black's at 20 MPa cracked 20 mm down, the others 6 mm
        r.update(height_m=0.024, startup_crack_depth_m=0.020 if (r["rock"], r["ambient_pressure_pa"]) == ("black", 20e6) else 0.006,
                 folder=f"{r['rock']}-{r['ambient_pressure_pa']:g}")
    means = trends.mean_rows(rows)
    assert [m["broken_by_first_touch"] for m in means] == [0, 0, 0, 1, 0, 0, 0, 0]
    ax = trends.force_trend_figure(means).legends[0]
    texts = [t.get_text() for t in ax.get_texts()]
    assert texts.count("hollow: the first touch cracked the block over halfway down") == 1
    from matplotlib.colors import same_color

    def hollow(fig):
        return [list(line.get_xdata()) for line in fig.axes[0].lines if same_color(line.get_markerfacecolor(), "white")]

    assert hollow(trends.force_trend_figure(means)) == [[20.0], [20.0]], "black's mean and mean peak at 20 MPa"
    assert hollow(trends.force_trend_figure(sweep_rows())) == []


@pytest.mark.parametrize("field, values, name, key, along", [
    ("depth", (0.5e-3, 1e-3, 1.5e-3), "depth", "depth_m", (0.5e-3, 1e-3, 1.5e-3)),
    ("inclination", (40.0, 45.0, 50.0), "rake_angle", "rake_angle_deg", (20.0, 15.0, 10.0)),  # 90 - inclination - 60 / 2
    ("permeability", (None, 1e-14, 1e-13), "permeability", "permeability_m2", (1e-15, 1e-14, 1e-13)),  # None: SEAWATER's
    ("speed", (0.5, 1.0, 2.0), "speed", "speed_m_per_s", (0.5, 1.0, 2.0)),
    ("tip_angle", (50.0, 60.0, 70.0), "tip_angle", "tip_angle_deg", (50.0, 60.0, 70.0)),
    ("tool_friction", (0.0, 0.25, 0.5), "tool_friction", "tool_friction", (0.0, 0.25, 0.5)),
    ("damping", (None, 0.3, 0.5), "damping", "damping", (0.1, 0.3, 0.5)),  # None: CUTTING_DAMPING
    ("height", (None, 0.012, 0.018), "height", "height_m", (0.006, 0.012, 0.018)),  # None: the paper's 120 mm times the scale
    ("width", (None, 0.02, 0.025), "width", "width_m", (0.015, 0.02, 0.025)),
])
def test_at_one_pressure_a_sweep_s_trends_run_along_what_it_varies(field, values, name, key, along):
    rows = [swept(dataclasses.replace(small(10e6), **{field: v}), float(k)) for k, v in enumerate(values)]
    axis, means = along_what_varies(rows)
    assert axis.name == name and [m[key] for m in means] == pytest.approx(along)
    assert {m["rock"] for m in means} == {"black"}
    fig = trends.force_trend_figure(means, axis)
    assert fig.axes[0].get_xscale() == ("log" if axis.log else "linear")

    def fits(figure):
        return [t.get_text() for t in figure.axes[0].get_legend().get_texts() if " fit: y =" in t.get_text()]

    assert len(fits(fig)) == (0 if axis.log else 2), "no straight line through a logarithmic axis"
    assert fits(trends.force_trend_figure(means[:2], axis)) == [], "two points fit any line: no fit through them"


def test_a_sweep_of_seeds_alone_has_no_trend_and_its_figures_go_when_rerun_so(tmp_path):
    rows = [swept(small(p), 1.0 + p / 1e6) for p in (0.0, 10e6)]
    assert [p.name for p in trend_figures(rows, tmp_path)] == \
        ["crack_ratio_vs_pressure.png", "force_vs_pressure.png", "specific_energy_vs_pressure.png",
         "work_shares_vs_pressure.png"]
    (tmp_path / "mine.png").write_text("a person's own")
    seeds = [swept(small(10e6, seed=seed), 1.0) for seed in (1, 2)]
    assert along_what_varies(seeds) == (None, []) and trend_figures(seeds, tmp_path) == []
    assert [p.name for p in tmp_path.iterdir()] == ["mine.png"]
    depths = [swept(small(10e6, depth=d), d * 1e3) for d in (0.5e-3, 1e-3)]
    assert [p.name for p in trend_figures(depths, tmp_path)][1] == "force_vs_depth.png"
    assert sorted(p.name for p in tmp_path.iterdir()) == \
        ["crack_ratio_vs_depth.png", "force_vs_depth.png", "mine.png", "specific_energy_vs_depth.png",
         "work_shares_vs_depth.png"]


def test_a_sweep_of_the_scale_alone_runs_along_the_scale_in_one_line_though_depth_and_distance_follow_it():
    rows = [swept(Case(rock="black", scale=s, dry=True), s * 10) for s in (0.1, 0.2, 0.4)]
    axis, means = along_what_varies(rows)
    assert axis.name == "scale" and [m["scale"] for m in means] == [0.1, 0.2, 0.4]
    assert {m["rock"] for m in means} == {"black"}
    # A depth of its own, the same at every scale: still the scale's line, the depth not told apart.
    rows = [swept(Case(rock="black", scale=s, depth="1mm"), 1.0) for s in (0.1, 0.2)]
    assert along_what_varies(rows)[0].name == "scale" and {m["rock"] for m in along_what_varies(rows)[1]} == {"black"}
    # A block size given as the scale's own: the same line as one left to the scale.
    rows = [swept(Case(rock="black", scale=s, height=0.12 * s), 1.0) for s in (0.1, 0.2)] + [swept(Case(scale=0.4), 1.0)]
    assert along_what_varies(rows)[0].name == "scale" and {m["rock"] for m in along_what_varies(rows)[1]} == {"black"}


def test_a_line_names_what_else_varies_in_its_unit_and_an_old_summary_s_missing_values_are_none():
    rows = [swept(small(p, speed=v, depth=d), 1.0) for p in (0.0, 10e6) for v in (0.5, 2.0) for d in ("1mm", "2mm")]
    lines = {m["rock"] for m in along_what_varies(rows)[1]}
    assert lines == {f"black, speed {v:g} m/s, depth {d:g} mm" for v in (0.5, 2.0) for d in (1, 2)}
    # A block height left to the scale (6 mm at scale 0.05) is named as what it is.
    rows = [swept(small(p, height=h), 1.0) for p in (0.0, 10e6) for h in (None, "12mm")]
    assert {m["rock"] for m in along_what_varies(rows)[1]} == {"black, height 6 mm", "black, height 12 mm"}
    old = swept(small(0.0), 1.0)
    del old["fragment_area_d50_m2"]  # saved before the value was in a summary
    means = along_what_varies([old, swept(small(10e6), 2.0)])[1]
    assert [m["fragment_area_d50_m2"] for m in means] == [None, 2.0] and [m["mean_force_n_per_m"] for m in means] == [1.0, 2.0]


def test_cutting_theory_lines_leave_the_axis_to_the_forces():
    rows = [swept(small(10e6, depth=d), d * 1e6) for d in (1e-3, 2e-3)]  # 1 and 2 kN/m
    for r, d in zip(rows, (1e-3, 2e-3)):
        r["theory_nishimatsu_n_per_m"], r["theory_evans_n_per_m"] = 1.5e6 * d, 100e6 * d
    axis, means = along_what_varies(rows)
    ax = trends.force_trend_figure(means, axis).axes[0]
    theory = {line.get_label(): line.get_ydata() for line in ax.get_lines() if "(dry)" in line.get_label()}
    # Evans's lies above the axis: its legend entry says where.
    assert theory["black, Nishimatsu (dry)"] == pytest.approx([1.5, 3.0])
    assert theory["black, Evans (dry) 100-200 kN/m, above the axis"] == pytest.approx([100, 200])
    assert ax.get_ylim()[1] < 10, "Evans's 100-200 kN/m do not squash the forces"


def test_a_sweep_s_trends_run_along_the_field_asked_for_and_a_field_not_varied_draws_none():
    rows = [swept(small(p, depth=d), 1.0) for p in (0.0, 10e6) for d in ("1mm", "2mm")]
    assert along_what_varies(rows)[0] == trends.PRESSURE
    axis, means = along_what_varies(rows, along="depth")
    assert axis.name == "depth" and {m["rock"] for m in means} == {"black, pressure 0 MPa", "black, pressure 10 MPa"}
    assert along_what_varies(rows, along="speed") == (None, [])
    with pytest.raises(ValueError, match=r"^along: one of pressure, depth, speed, inclination, .* got 'rake'"):
        along_what_varies(rows, along="rake")
    # The name the figures' files carry is the field's: rake_angle stands for inclination.
    tools = [swept(small(0.0, inclination=i), 1.0) for i in (40.0, 50.0)]
    assert check_along("rake_angle") == "inclination" and along_what_varies(tools, along="rake_angle")[0].name == "rake_angle"
    assert [r["rake_angle_deg"] for r in tools] == [90 - 40 - 30, 90 - 50 - 30], "sweep.csv's column beside the inclination"
    # What the defaults left empty stand for: the scale's block (0.05 of 300 x 120 mm), the paper's k.
    assert (tools[0]["width"], tools[0]["width_m"], tools[0]["height_m"], tools[0]["permeability_m2"]) == \
        (None, pytest.approx(0.015), pytest.approx(0.006), 1e-15)
