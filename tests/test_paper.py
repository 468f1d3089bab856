"""Rock-cutting theory against its closed forms worked by hand, and the study's report from known rows."""

import pytest

from smsdem import paper, theory, trends


def test_nishimatsu_reduces_to_2cd_over_n_plus_1_for_a_frictionless_vertical_tool():
    # phi = alpha = psi = 0: F = 2 c d / (n + 1) with n = 11.3.
    assert theory.nishimatsu(10e6, 0.0, 0.01, 0.0, 0.0) == pytest.approx(2 * 10e6 * 0.01 / 12.3)


def test_nishimatsu_at_angles_worked_by_hand():
    # phi = 60, alpha = 30, psi = 0: cos(phi) = 1/2, cos(psi - alpha) = sqrt(3)/2,
    # sin(phi - alpha + psi) = 1/2 and n + 1 = 12.3 - 5.4 = 6.9, so F = sqrt(3) c d / 6.9.
    assert theory.nishimatsu(10e6, 60.0, 0.01, 30.0, 0.0) == pytest.approx(3**0.5 * 10e6 * 0.01 / 6.9, rel=1e-12)
    # phi = 30, alpha = 0, psi = 30: cos(phi) = cos(psi - alpha) = sin(phi - alpha + psi) = sqrt(3)/2,
    # so F = 2 c d (3/4) / (12.3 (1 - sqrt(3)/2)).
    assert theory.nishimatsu(10e6, 30.0, 0.01, 0.0, 30.0) == pytest.approx(
        1.5 * 10e6 * 0.01 / (12.3 * (1 - 3**0.5 / 2)), rel=1e-12)


def test_nishimatsu_grows_with_friction_and_depth():
    base = theory.nishimatsu(9.31e6, 32.19, 0.015, 15.0, 0.0)
    assert theory.nishimatsu(9.31e6, 32.19, 0.030, 15.0, 0.0) == pytest.approx(2 * base)
    assert theory.nishimatsu(9.31e6, 32.19, 0.015, 15.0, 20.0) > base
    # The paper's black sample at 15 mm with a 15 degree rake: a few tens of kN/m (physics.md 6).
    assert 20e3 < base < 100e3


def test_evans_at_theta_30_degrees_is_twice_sigma_t_d():
    # theta = (90 - alpha)/2 + psi = 30 deg for alpha = 30, psi = 0: sin = 1/2, F = 2 sigma_t d.
    assert theory.evans(4e6, 0.01, 30.0, 0.0) == pytest.approx(2 * 4e6 * 0.01)
    assert theory.evans(3.84e6, 0.015, 15.0, 0.0) > theory.nishimatsu(9.31e6, 32.19, 0.015, 15.0, 0.0)


def test_a_cut_s_case_holds_the_theory_for_its_own_tool_and_a_rock_without_lab_values_none():
    import math

    import smsdem as sd
    from smsdem.cutting import CuttingCase

    def band(rock, cutter):
        block = sd.Specimen.rectangle(0.012, 0.006, rock, seed=1)
        case = CuttingCase(block, cutter, settle=0.0, record_spacing=1e-4, snapshot_interval=1e-3, ambient_pressure=0.0,
                           damping=0.1)
        return case.description["cutting_theory_n_per_m"]

    cutter = sd.Cutter.wedge(tip_angle=50, inclination=40, depth=0.001, friction=0.2)  # rake 25 deg
    m, psi = sd.BLACK.macro, math.degrees(math.atan(0.2))
    assert band(sd.BLACK, cutter) == {
        "nishimatsu": theory.nishimatsu(m["cohesion_pa"], m["friction_angle_deg"], 0.001, 25.0, psi),
        "evans": theory.evans(m["tensile_strength_pa"], 0.001, 25.0, psi)}
    assert band(sd.PAPER_BLACK, cutter) is None  # Table 3 as printed: never measured as a preset
    # Outside Evans's formula: its chip angle (90 - rake) / 2 + psi at 90 degrees (1 - sin = 0).
    assert theory.for_cut(m, 0.001, rake_angle=0.0, tool_friction=1.0).keys() == {"nishimatsu"}
    assert theory.for_cut(m, 0.001, rake_angle=0.0, tool_friction=0.9).keys() == {"nishimatsu", "evans"}
    # Each from the lab values it takes: a rock with a tensile strength alone (as a calibration
    # to UCS, tensile strength and E leaves it) has Evans's.
    assert theory.for_cut({**m, "friction_angle_deg": float("nan")}, 0.001, 15.0, 0.5).keys() == {"evans"}
    assert theory.for_cut({"tensile_strength_pa": 4e6}, 0.001, 15.0, 0.5) == {"evans": theory.evans(4e6, 0.001, 15.0, math.degrees(math.atan(0.5)))}
    assert theory.for_cut({"ucs_pa": 35e6}, 0.001, 15.0, 0.5) is None
    assert theory.left_out({"tensile_strength_pa": 4e6}, 15.0, 0.5) == {
        "nishimatsu": "the rock's lab values (Rock.macro) hold no cohesion_pa or friction_angle_deg"}
    assert theory.left_out(m, 0.0, 1.0).keys() == {"evans"} and theory.left_out(m, 15.0, 0.5) == {}


def _rows(slope_black=1.5):
    rows = []
    for rock, slope in (("black", slope_black), ("white", 0.7)):
        for k, p in enumerate(paper.PRESSURES_MPA):
            rows.append({
                "rock": rock, "ambient_pressure_pa": p * 1e6, "folder": f"{rock}-{p}MPa",
                "mean_force_n_per_m": (10 + slope * p) * 1e3, "mean_peak_force_n_per_m": (20 + slope * p) * 1e3,
                "specific_energy_j_per_m3": (1 + 0.1 * p) * 1e6, "cracks_tensile": 100 + k, "cracks_shear": 10,
                "tensile_shear_ratio": (100 + k) / 10, "fragments": 5 + k, "fragments_of_one_grain": 2, "fragment_area_d50_m2": 1e-5 / (1 + k),
                # The first touch cracks the 24 mm block 20 mm down at 30 MPa, 6 mm at the others.
                "cracks_before_engagement": 55, "startup_crack_depth_m": 0.020 if p == 30 else 0.006,
                "case": {"height_m": 0.024, "damping": 0.1},
                "tool_work_shares": {"damping": 0.6 if p == 0 else 0.2},
            })
    return rows


def test_the_report_states_the_trends_the_fits_and_the_theory(tmp_path):
    path = paper.write_report(_rows(), 0.2, tmp_path, wall_time=60.0)
    text = path.read_text()
    assert "black mean peak force: y = 1.50 x + 20.00" in text
    assert "white mean force: y = 0.70 x + 10.00" in text
    assert text.count("rises with pressure: **yes**") == 6
    assert "chips finer at 30 MPa than at 0 MPa (area-weighted median chip, d50): **yes**" in text
    assert "| black | 10 | 25.00 | 35.00 | 175.0 | 76.0 |" in text
    assert "Dai, Li & Li (2022)" in text and "white rows give its line fit's value, marked (fit)" in text
    assert paper._number(4.78, 1e-3) == "0.0048", "a force of a few N/m is not shown as 0.00 kN/m"
    assert "Nishimatsu" in text and "Evans" in text
    # 55 of each run's 110-113 cracks before the engagement.
    assert ("- The tool's first touch: in 2 of 8 runs its cracks reached more than halfway down the block before "
            "the cut engaged, and 49% of all the cracks formed before then. There the intact rock held") in text
    # The damping the runs took, and its share of the work at 0 MPa (0.6 in both rocks' rows).
    assert "- The local damping: 0.1 in these runs (the cut's default 0.1, physics.md's; the paper gives none" in text
    assert "it took 60% of the tool's work at 0 MPa. It moves the pressure effect" in text
    for name in ("crack_ratio_vs_pressure", "force_vs_pressure", "specific_energy_vs_pressure", "work_shares_vs_pressure"):
        assert (tmp_path / "figures" / f"{name}.png").is_file()


def test_a_study_whose_first_touches_stayed_shallow_is_not_told_they_broke_its_blocks(tmp_path):
    rows = _rows()
    for r in rows:
        r["startup_crack_depth_m"] = 0.006  # a quarter of the 24 mm block
    text = paper.write_report(rows, 0.2, tmp_path, wall_time=1.0).read_text()
    assert "in 0 of 8 runs its cracks reached more than halfway down" in text and "There the intact rock" not in text


def test_the_report_says_so_when_a_trend_is_missing(tmp_path):
    text = paper.write_report(_rows(slope_black=-0.5), 0.2, tmp_path, wall_time=1.0).read_text()
    assert "- black: mean force rises with pressure: **no**" in text
    assert "- white: mean force rises with pressure: **yes**" in text


def test_an_interrupted_study_stops_and_goes_on_where_it_stopped(tmp_path, monkeypatch):
    from smsdem import case_folder
    from smsdem.case import Case

    calls = []
    real_run = Case.run

    def run(self, out=None, **kw):
        calls.append((self.rock, self.pressure, kw.get("resume")))
        result = real_run(self, out, **kw)
        if len(calls) == 2:  # the second case is interrupted (Ctrl-C)
            result.run["interrupted"] = True
            case_folder.save(self, result, out, figures=False)
        return result

    monkeypatch.setattr(Case, "run", run)
    monkeypatch.setattr(paper, "Case", lambda **kw: Case(distance=0.001, **kw))  # the study's cases, cut short
    with pytest.raises(KeyboardInterrupt):
        paper.run_study(0.1, tmp_path, progress=False)
    assert calls == [("black", 0.0, False), ("black", 10e6, False)]  # new folders: fresh runs
    calls.clear()
    monkeypatch.setattr(paper, "PRESSURES_MPA", (0, 10))
    monkeypatch.setattr(paper, "ROCK_NAMES", ("black",))
    rows = paper.run_study(0.1, tmp_path, progress=False)
    # The finished run is reused; the interrupted one, whose folder is there, is resumed.
    assert calls == [("black", 10e6, True)] and len(rows) == 2


def test_several_seeds_give_means_their_spread_and_how_many_seeds_hold_each_trend(tmp_path):
    # Seed 1 has black's mean force dip from 10 to 20 MPa; seed 2 rises; their mean rises.
    one, two = _rows(), _rows()
    for r in one:
        r["seed"] = 1
    for r in two:
        r["seed"] = 2
        r["mean_force_n_per_m"] += 4e3 * r["ambient_pressure_pa"] / 10e6
    one[2]["mean_force_n_per_m"] = one[1]["mean_force_n_per_m"] - 1e3  # black, 20 MPa
    means = {(m["rock"], m["ambient_pressure_pa"]): m for m in trends.mean_rows(one + two)}
    m = means[("black", 20e6)]
    assert m["mean_force_n_per_m"] == pytest.approx((24e3 + 48e3) / 2)
    assert m["mean_force_n_per_m_std"] == pytest.approx(abs(48e3 - 24e3) / 2 ** 0.5)
    assert m["mean_peak_force_n_per_m_std"] == 0 and m["seeds"] == [1, 2]
    text = paper.write_report(one + two, 0.2, tmp_path, wall_time=1.0).read_text()
    assert "- black: mean force rises with pressure: **yes** (alone in 1 of 2 seeds)" in text
    assert "- white: mean force rises with pressure: **yes** (alone in 2 of 2 seeds)" in text
    assert "| black | 20 | 36.00 +- 16.97 | 50.00 +- 0.00 |" in text
    assert "the mean over seeds 1, 2" in text


def test_the_study_refuses_seeds_that_are_not_different_whole_numbers(tmp_path):
    for seeds in ([], [1, 1], [-1], [1.5]):
        with pytest.raises(ValueError, match="seeds: one or more different whole numbers"):
            paper.run_study(0.1, tmp_path, seeds=seeds, progress=False)
    from smsdem.cli import main

    with pytest.raises(SystemExit, match="--seeds: different whole numbers >= 0 separated by commas, got '1,x'"):
        main(["paper", "--seeds", "1,x", "--out", str(tmp_path)])


def test_nishimatsu_s_exponent_bounds_the_rake_angles_it_is_given_for():
    import smsdem as sd

    # n + 1 = 12.3 - 0.18 alpha reaches 0 at 68.3 degrees: past it the force would turn negative.
    assert "nishimatsu" in theory.for_cut(sd.BLACK.macro, 0.001, rake_angle=68.0, tool_friction=0.0)
    assert theory.for_cut(sd.BLACK.macro, 0.001, rake_angle=70.0, tool_friction=0.0).keys() == {"evans"}
