"""Lab tests: the paper's Eq. 1-2, the Mohr-Coulomb fit, and the virtual uniaxial compression test."""

import dataclasses
import json
import math
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path
from unittest import mock

import numpy as np
import pytest

import smsdem as sd
from conftest import assert_plain
from smsdem import gauges, jaws, lab, lab_loading, strength


def test_lab_data_formulas():
    assert strength.compressive_strength(1.0e5, 1.0e-3) == pytest.approx(1.0e8)
    # A 25 mm disk failing under 2 kN per metre: 2 F / (pi D) = 50.9 kPa.
    assert strength.brazilian_tensile_strength(2.0e3, 0.025) == pytest.approx(2 * 2.0e3 / (math.pi * 0.025))
    with pytest.raises(ValueError, match="^area"):
        strength.compressive_strength(1.0, 0.0)


def test_mohr_coulomb_fit_recovers_the_papers_black_sample():
    # Table 2 obeys Mohr-Coulomb exactly (physics.md): c = 9.31 MPa, phi = 32.19 deg give UCS 33.73 MPa.
    c, phi = 9.31e6, math.radians(32.19)
    ucs = 2 * c * math.cos(phi) / (1 - math.sin(phi))
    q = (1 + math.sin(phi)) / (1 - math.sin(phi))
    sigma3 = np.array([2e6, 5e6, 8e6, 10e6])
    fit = strength.mohr_coulomb_fit(sigma3, ucs + q * sigma3)
    assert fit.cohesion_pa == pytest.approx(c, rel=1e-9)
    assert fit.friction_angle_deg == pytest.approx(32.19, rel=1e-9)
    assert fit.ucs_pa == pytest.approx(33.73e6, rel=1e-3)
    assert_plain(dataclasses.asdict(fit), "fit")  # polyfit's numpy floats, whose repr is np.float64(...)
    # Both samples' Table 2 cohesions are the line of slope phi through their UCS, to four digits.
    assert strength.mohr_coulomb_cohesion(33.73e6, 32.19) == pytest.approx(9.31e6, rel=5e-4)
    assert strength.mohr_coulomb_cohesion(20.57e6, 29.67) == pytest.approx(5.98e6, rel=5e-4)
    with pytest.raises(ValueError, match="^sigma3, sigma1"):
        strength.mohr_coulomb_fit([2e6], [40e6])
    with pytest.raises(ValueError, match="^sigma1: the peaks rise"):
        strength.mohr_coulomb_fit([2e6, 5e6], [40e6, 41e6])


@pytest.fixture(scope="module")
def compression():
    return lab.uniaxial_compression(sd.PAPER_BLACK, width=0.0125, height=0.025, seed=1)


def test_uniaxial_compression_rises_peaks_and_fails(compression):
    r = compression
    k = int(np.argmax(r.axial_stress))
    assert r.ucs_pa == r.axial_stress[k] > 0
    assert r.axial_stress[-1] < 0.7 * r.ucs_pa, "the test runs past the peak until the stress has fallen"
    assert (np.diff(r.axial_strain) > 0).all()
    # Secant modulus and Poisson's ratio at half the peak.
    half = int(np.argmax(r.axial_stress >= 0.5 * r.ucs_pa))
    assert r.young_modulus_pa == pytest.approx(r.axial_stress[half] / r.axial_strain[half])
    assert 0.0 < r.poisson_ratio < 0.5
    # The platens' closure holds the compliance of their contacts and of the specimen's ends besides
    # the rock's, in series: the gauge bands inside shorten less, so the rock itself is stiffer.
    rising = slice(1, k + 1)
    assert (0 < r.gauge_strain[rising]).all() and (r.gauge_strain[rising] < r.axial_strain[rising]).all()
    assert r.young_modulus_gauge_pa == pytest.approx(r.axial_stress[half] / r.gauge_strain[half])
    assert r.young_modulus_gauge_pa > r.young_modulus_pa
    assert r.cracks_tensile[-1] + r.cracks_shear[-1] > r.cracks_tensile[k] + r.cracks_shear[k] >= 0
    s = r.summary()
    assert {"ucs_pa", "young_modulus_pa", "poisson_ratio", "young_modulus_gauge_pa", "poisson_ratio_gauge", "cracks_tensile",
            "cracks_shear"} <= set(s)
    assert_plain(s)


def test_a_biaxial_summary_holds_python_numbers(monkeypatch):
    # Not the loading under test: each test's "curve" peaks at 3 MPa plus four times its confinement,
    # the envelope's values numpy's polyfit gives.
    monkeypatch.setattr(lab, "_biaxial_one", lambda spec, s, *a: lab.BiaxialCurve(*[np.zeros(2)] * 7)._replace(
        axial_stress=np.array([0.0, 3e6 + 4 * s])))
    spec = sd.Specimen.rectangle(0.006, 0.006, sd.BLACK, seed=1)
    s = lab.biaxial(sd.BLACK, (2e6, 5e6), specimen=spec).summary()
    assert_plain(s)
    assert s["friction_angle_deg"] == pytest.approx(math.degrees(math.asin(3 / 5))) and s["envelope_ucs_pa"] == pytest.approx(3e6)


def test_the_lateral_strain_is_the_bands_widening_whatever_its_drift_rotation_or_one_grain_doing():
    rng = np.random.default_rng(4)
    x0 = rng.uniform([0.0, 0.0], [0.025, 0.025], (400, 2))  # m
    # 1e-4 widening, 3e-4 shortening, a rotation of 2e-3 rad and a drift of 5 um.
    gradient = np.array([[1e-4, -2e-3], [2e-3, -3e-4]])
    x = x0 + (x0 - x0.mean(axis=0)) @ gradient.T + [5e-6, -1e-6]
    inside = np.arange(len(x0))
    assert gauges.lateral_strain(x, x0, inside) == pytest.approx(1e-4, rel=1e-9)
    # One edge grain pushed out by 20 um: the width between the outermost grains (the reading
    # before the fit) makes the strain several times what it is; the fit moves by 11 %.
    edge = int(np.argmax(x0[:, 0]))
    x[edge, 0] += 20e-6
    assert gauges.lateral_strain(x, x0, inside) == pytest.approx(1e-4, rel=0.15)
    r = np.full(len(x0), 1e-4)
    assert gauges.width_at_mid_height(x, r, 0.0125, 1.0) / gauges.width_at_mid_height(x0, r, 0.0125, 1.0) - 1 > 5e-4
    # Too few particles, or all in one column: no strain is read, rather than a minimum-norm guess.
    assert np.isnan(gauges.lateral_strain(x, x0, inside[:2]))
    column = x0.copy()
    column[:, 0] = 0.01
    assert np.isnan(gauges.lateral_strain(column + 1e-6, column, inside))


def _assert_pngs(folder, *names):
    for name in names:
        assert (folder / f"{name}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", name


def test_the_folder_holds_the_specimen_as_the_test_left_it(compression, tmp_path):
    # For ParaView: the grains where they ended, each one's displacement, the bonds no crack broke,
    # and the cracks; a PFC user looks at the failed specimen, not at the packing.
    out = compression.save(tmp_path / "ucs")
    spec, end = compression.specimen, compression.positions_at_end
    positions, _, fields = sd.vtk.read_particles(out / "snapshots" / "particles_end.vtp")
    np.testing.assert_array_equal(positions, end)
    moved = fields["displacement_m"]
    np.testing.assert_array_equal(moved, end - spec.positions)
    top, bottom = spec.positions[:, 1] > 0.9 * 0.025, spec.positions[:, 1] < 0.1 * 0.025
    assert moved[top, 1].mean() < 0 < moved[bottom, 1].mean(), "the platens closed on the specimen"
    bonds = sd.vtk.read_polydata(out / "snapshots" / "bonds_end.vtp")["cell_data"]["bond"]
    broken = {(int(i), int(j)) for i, j in zip(compression.cracks["i"], compression.cracks["j"])}
    assert len(bonds) == len(spec.bond_pairs) - len(compression.cracks) > 0
    assert not broken & {tuple(map(int, spec.bond_pairs[k])) for k in bonds}
    cracks = sd.vtk.read_polydata(out / "snapshots" / "cracks_end.vtp")
    assert len(cracks["points"]) == len(compression.cracks)
    assert (out / "snapshots.pvd").is_file()


def test_cli_writes_the_ucs_summary(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "smsdem", "lab", "ucs", "--rock", "paper-black", "--out", str(tmp_path),
         "--width", "12.5mm", "--height", "25mm", "--seed", "1", "--quiet"],
        check=True, capture_output=True,
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["ucs_pa"] > 0 and s["young_modulus_pa"] > 0 and 0 < s["poisson_ratio"] < 0.5
    # What it takes to run the test again: the rock, the specimen's size and its packing's seed.
    assert (s["rock"], s["width_m"], s["height_m"], s["seed"]) == (sd.PAPER_BLACK.name, pytest.approx(0.0125), pytest.approx(0.025), 1)
    # The whole rock as run, as a cut's summary holds it: a preset's name alone would not say what
    # a later version changed, nor a rock file's which file.
    assert sd.Rock.from_dict(s["rock_parameters"]) == sd.PAPER_BLACK and s["version"] == sd.__version__
    assert s["damping"] == 0.7 and 0 < s["locked_in_stress_pa"] < 1e-4 * sd.PAPER_BLACK.contact.modulus
    assert (tmp_path / "curve.csv").read_text().startswith("axial_strain,lateral_strain,axial_stress_pa")
    _assert_pngs(tmp_path / "figures", "curve", "cracks")
    # The crack log, one row a broken bond, as a cut's cracks.csv has it: the summary's counts.
    cracks = np.genfromtxt(tmp_path / "cracks.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
    assert cracks.dtype.names == ("time_s", "step", "x_m", "y_m", "mode", "i", "j", "nx", "ny")
    assert ((cracks["mode"] == "tensile").sum(), (cracks["mode"] == "shear").sum()) == (s["cracks_tensile"], s["cracks_shear"])


def _segment_distance(x: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Distance from each point of `x` to the segment from `a` to `b`."""
    t = np.clip((x - a) @ (b - a) / ((b - a) @ (b - a)), 0.0, 1.0)
    return np.linalg.norm(x - (a + t[:, None] * (b - a)), axis=1)


def test_the_brazilian_jaws_are_isrm_arcs_touching_the_disk_only_at_its_poles():
    spec = sd.Specimen.disk(0.0125, sd.PAPER_BLACK, seed=1)
    x, r = spec.positions, spec.radii
    bottom_y, top_y = (x[:, 1] - r).min(), (x[:, 1] + r).max()
    centre_x, radius = 0.5 * ((x[:, 0] - r).min() + (x[:, 0] + r).max()), 0.5 * (top_y - bottom_y)
    for pole_y, facing in ((bottom_y, +1), (top_y, -1)):
        face_y = jaws.jaw_face(x, r, centre_x, pole_y, radius, 1.5, facing)
        assert facing * (pole_y - face_y) >= 0, "a jaw only backs off from the pole"
        jaw = jaws.jaw_outline(centre_x, face_y, radius, 1.5, facing)
        arc = jaw[: jaws.JAW_SEGMENTS + 1]
        # Its segments are tangent to the ISRM circle, the middle one at the pole.
        centre = np.array([centre_x, face_y + facing * 1.5 * radius])
        middles = 0.5 * (arc[1:] + arc[:-1])
        assert np.linalg.norm(middles - centre, axis=1) == pytest.approx(1.5 * radius, rel=1e-12)
        assert middles[jaws.JAW_SEGMENTS // 2] == pytest.approx([centre_x, face_y])
        # Every particle clears every segment of the jaw (its back included), and one just touches.
        clearance = np.min([_segment_distance(x, a, b) for a, b in zip(jaw, np.roll(jaw, -1, axis=0))], axis=0) - r
        assert clearance.min() == pytest.approx(0.0, abs=1e-12)
    with pytest.raises(ValueError, match="^jaw_ratio"):
        lab.brazilian(sd.PAPER_BLACK, diameter=0.0125, jaw_ratio=0.9)


def test_a_lab_test_refuses_a_specimen_of_another_rock_and_bad_record_counts_before_any_work(compression):
    black = compression.specimen
    for test in (lab.uniaxial_compression, lab.brazilian, lab.biaxial):
        with pytest.raises(ValueError, match=r"^specimen: packed and bonded as .black \(paper's Table 3\)., but the test is of 'white'"):
            test(sd.WHITE, specimen=black)
        with pytest.raises(ValueError, match="^records: a whole number >= 1"):
            test(sd.PAPER_BLACK, specimen=black, records=0)


def test_brazilian_disk_splits_at_its_peak_force(tmp_path):
    r = lab.brazilian(sd.PAPER_BLACK, diameter=0.0125, seed=1)
    assert r.tensile_strength_pa == pytest.approx(2 * r.force.max() / (math.pi * r.diameter))
    assert r.force[-1] < 0.7 * r.force.max() and r.cracks_tensile[-1] > 0
    assert 0.0122 < r.diameter < 0.0126
    assert_plain(r.summary())
    assert r == r and r != dataclasses.replace(r) and r.specimen != dataclasses.replace(r.specimen)  # identity, not arrays
    assert repr(r).startswith("BrazilianResult(tensile_strength_pa=") and len(repr(r)) < 200, "its numbers, not its curves"
    subprocess.run(
        [sys.executable, "-m", "smsdem", "lab", "brazilian", "--rock", "paper-black", "--out", str(tmp_path), "--diameter", "0.0125",
         "--seed", "1", "--quiet"],
        check=True, capture_output=True,
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["tensile_strength_pa"] == pytest.approx(r.tensile_strength_pa) and s["porosity"] == r.specimen.porosity
    _assert_pngs(tmp_path / "figures", "curve", "cracks")
    assert len((tmp_path / "cracks.csv").read_text().splitlines()) == 1 + len(r.cracks)
    # The crack log the figure draws is the test's: its count is the curve's last.
    assert len(r.cracks) == r.cracks_tensile[-1] + r.cracks_shear[-1]
    # From Python, the folder the CLI wrote, its packing's seed included.
    mine = r.save(tmp_path / "py", figures=False)
    for name in ("curve.csv", "cracks.csv"):
        assert (mine / name).read_text() == (tmp_path / name).read_text(), name
    assert json.loads((mine / "summary.json").read_text()) == s and s["seed"] == 1
    with pytest.raises(ValueError, match=r"^out: .* holds an earlier run \(summary\.json\); give another folder or overwrite=True"):
        r.save(mine)
    assert (r.save(mine, overwrite=True) / "figures" / "curve.png").exists()


def test_biaxial_holds_its_confinement_and_fits_mohr_coulomb(tmp_path):
    subprocess.run(
        [sys.executable, "-m", "smsdem", "lab", "biaxial", "--rock", "paper-black", "--out", str(tmp_path), "--confining", "2e6,5e6",
         "--width", "12.5mm", "--height", "25mm", "--seed", "1", "--quiet"],
        check=True, capture_output=True,
    )
    s = json.loads((tmp_path / "summary.json").read_text())
    low, high = s["peak_stress_pa"]
    assert high > low > 2e6, "confinement strengthens the rock"
    assert s["friction_angle_deg"] > 0 and s["envelope_cohesion_pa"] > 0
    fit = strength.mohr_coulomb_fit([2e6, 5e6], [low, high])
    assert s["envelope_cohesion_pa"] == pytest.approx(fit.cohesion_pa)
    assert s["envelope_ucs_pa"] == pytest.approx(fit.ucs_pa)
    _assert_pngs(tmp_path / "figures", "curve", "envelope", "dilatancy", "cracks_2MPa", "cracks_5MPa")
    assert s["platen_speed_m_per_s"] == 0.05 and 0.1 < s["porosity"] < 0.3
    compaction = []
    for k, sigma3 in enumerate((2, 5)):
        curve = np.genfromtxt(tmp_path / f"curve_{sigma3}MPa.csv", delimiter=",", names=True)
        # The uniaxial test's curve.csv columns first, in its order.
        assert curve.dtype.names[:5] == ("axial_strain", "lateral_strain", "axial_stress_pa", "cracks_tensile", "cracks_shear")
        assert (s["cracks_tensile"][k], s["cracks_shear"][k]) == (curve["cracks_tensile"][-1], curve["cracks_shear"][-1])
        # Each test's crack log, one row a broken bond, as a cut's cracks.csv has it: the summary's counts.
        cracks = np.genfromtxt(tmp_path / f"cracks_{sigma3}MPa.csv", delimiter=",", names=True, dtype=None, encoding="utf-8")
        assert (cracks["mode"] == "tensile").sum() == s["cracks_tensile"][k] > 0
        assert (cracks["mode"] == "shear").sum() == s["cracks_shear"][k]
        strain, stress, held = curve["axial_strain"], curve["axial_stress_pa"], curve["confining_stress_pa"]
        lateral, volumetric = curve["lateral_strain"], curve["volumetric_strain"]
        # The servo holds the side walls at the confining stress while the platens load.
        assert np.median(held) == pytest.approx(sigma3 * 1e6, rel=0.05)
        assert np.allclose(volumetric, strain - lateral)
        # A cracking rock dilates: it compacts first, starts to dilate before its peak stress and
        # ends larger than it began; more confinement compacts it further before it does.
        early = len(strain) // 10
        assert 0 < lateral[early] < 0.5 * strain[early], "a Poisson's ratio in (0, 0.5) while elastic"
        assert np.argmax(volumetric) < np.argmax(stress) and volumetric[-1] < 0 < volumetric.max()
        compaction.append(volumetric.max())
    assert compaction[1] > compaction[0]
    # Each confinement's failed specimen for ParaView: its own collection, intact bonds and cracks.
    for sigma3 in (2, 5):
        parts = {Path(d.get("file")).name for d in ET.parse(tmp_path / f"snapshots_{sigma3}MPa.pvd").iter("DataSet")}
        assert parts == {f"particles_{sigma3}MPa.vtp", f"bonds_{sigma3}MPa.vtp", f"cracks_{sigma3}MPa.vtp"}


def test_calibration_records_every_trial_and_names_what_it_missed(tmp_path):
    from smsdem.calibrate import TENSION_RESPONSE_MIN, Targets, calibrate, tension_response

    targets = Targets(ucs_pa=33.73e6, tensile_strength_pa=3.84e6, young_modulus_pa=9.85e9)
    record = tmp_path / "trials.jsonl"
    result = calibrate(sd.PAPER_BLACK, targets, trials=3, width=0.0125, height=0.025, diameter=0.0125, seed=1,
                       record=record, progress=False)
    assert_plain(result.summary())
    lines = [json.loads(line) for line in record.read_text().splitlines()]
    assert [t["trial"] for t in lines] == [0, 1, 2] == [t["trial"] for t in result.trials]
    best = min(lines, key=lambda t: t["worst_relative_error"])
    assert result.achieved["ucs_pa"] == best["ucs_pa"]
    # The calibrated rock carries what it measured as its lab values, not its start's.
    assert result.rock.macro == {k: result.achieved[k] for k in ("ucs_pa", "young_modulus_pa", "tensile_strength_pa")}
    # The uncalibrated start is 20 times too weak; three damped trials move the UCS most of the way.
    assert lines[0]["ucs_pa"] < 0.1 * targets.ucs_pa < 0.5 * lines[-1]["ucs_pa"]
    missed = [k for k, e in result.errors.items() if abs(e) > 0.05]
    named = "all targets met" if not missed else "missed " + ", ".join(f"{k} by {100 * result.errors[k]:+.1f} %" for k in missed)
    # A miss with a tension lever that moved nothing says so too (see the held-lever test below).
    response = tension_response(result.trials)
    held = bool(missed) and response is not None and response < TENSION_RESPONSE_MIN
    assert result.message.startswith(named) and ("the tension factor was held" in result.message) == held


def test_calibration_targets_come_from_toml(tmp_path):
    from smsdem.calibrate import Targets

    f = tmp_path / "black.toml"
    f.write_text("ucs_pa = 33.73e6\ntensile_strength_pa = 3.84e6\nyoung_modulus_pa = 9.85e9\n")
    assert Targets.from_toml(f) == Targets(33.73e6, 3.84e6, 9.85e9)
    f.write_text('ucs_pa = "33.73MPa"\ntensile_strength_pa = "3.84 MPa"\nyoung_modulus_pa = "9.85GPa"\n')  # as a case file's
    t = Targets.from_toml(f)
    assert (t.ucs_pa, t.tensile_strength_pa, t.young_modulus_pa) == pytest.approx((33.73e6, 3.84e6, 9.85e9), rel=1e-15)
    f.write_text("ucs_pa = 33.73e6\ntensile_strength_pa = 3.84e6\nyoung_modulus_pa = 9.85e9\nfriction_angle_deg = 32.19\n")
    assert Targets.from_toml(f).wanted() == {"ucs_pa": 33.73e6, "tensile_strength_pa": 3.84e6, "young_modulus_pa": 9.85e9,
                                             "friction_angle_deg": 32.19}
    f.write_text("ucs_pa = 33.73e6\n")
    with pytest.raises(ValueError, match="missing tensile_strength_pa, young_modulus_pa"):
        Targets.from_toml(f)
    f.write_text("ucs_pa = 33.73e6\ntensile_strength_pa = 3.84e6\nyoung_modulus_pa = 9.85e9\nfriction_angle = 32\n")
    with pytest.raises(ValueError, match="unknown keys friction_angle; the targets are ucs_pa, .*friction_angle_deg"):
        Targets.from_toml(f)
    with pytest.raises(ValueError, match="^friction_angle_deg: must be in"):
        Targets(33.73e6, 3.84e6, 9.85e9, friction_angle_deg=95.0)
    with pytest.raises(ValueError, match="^friction_angle_deg: 0.56 degrees is below any rock's .* not radians"):
        Targets(33.73e6, 3.84e6, 9.85e9, friction_angle_deg=0.56)
    with pytest.raises(ValueError, match="^ucs_pa: 33.73 Pa is implausibly small"):
        Targets(33.73, 3.84e6, 9.85e9)
    with pytest.raises(ValueError, match=r"^tensile_strength_pa: 3.373e\+07 Pa is not below the UCS \(3.84e\+06 Pa\); are "
                                         r"the two swapped\?$"):
        Targets(3.84e6, 33.73e6, 9.85e9)


def test_the_friction_angle_lever_moves_phi_b_part_of_the_angle_missed_within_its_range():
    from smsdem.calibrate import BOND_FRICTION_RANGE, DAMPING, _step

    wanted = {"ucs_pa": 30e6, "tensile_strength_pa": 3e6, "young_modulus_pa": 10e9, "friction_angle_deg": 32.0}
    got = {"ucs_pa": 30e6, "tensile_strength_pa": 3e6, "young_modulus_pa": 10e9, "friction_angle_deg": 22.0}
    factors = {"stiffness": 1.0, "strength": 1.0, "tension": 1.0, "bond_friction_angle": 30.0}
    _step(factors, [{**factors, **got}], wanted)
    # Every other target met: only phi_b moves, by DAMPING times the 10 degrees missed.
    assert factors == {"stiffness": 1.0, "strength": 1.0, "tension": 1.0, "bond_friction_angle": 30.0 + DAMPING * 10.0}
    factors["bond_friction_angle"] = 58.0
    _step(factors, [{**factors, **got}], wanted)
    assert factors["bond_friction_angle"] == BOND_FRICTION_RANGE[1]
    # No envelope could be fitted (NaN): phi_b stays where it is.
    _step(factors, [{**factors, **got, "friction_angle_deg": float("nan")}], wanted)
    assert factors["bond_friction_angle"] == BOND_FRICTION_RANGE[1]


def synthetic_lab(monkeypatch, start, response, ucs_response=0.0):
    """Replace the lab tests of a calibration with a rock whose E scales with the moduli, UCS with
    the bond strengths (and with the tension factor to `ucs_response`), and T/UCS with the tension
    factor to `response`; the start measures E 10 GPa, UCS 30 MPa, T 3 MPa."""
    from smsdem import calibrate as cal

    def measure(rock, specimens, disks, platen_speed, confining, executor, status=None):
        strength = rock.bond.cohesion / start.bond.cohesion
        tension = rock.bond.tensile_strength / start.bond.tensile_strength / strength
        ucs = 30e6 * strength * tension**ucs_response
        return {"young_modulus_pa": 10e9 * rock.contact.modulus / start.contact.modulus, "ucs_pa": ucs,
                "tensile_strength_pa": 0.1 * ucs * tension**response}

    monkeypatch.setattr(cal, "_measure", measure)
    monkeypatch.setattr(cal, "Specimen", mock.Mock())


def test_the_tension_step_uses_the_response_it_measured(monkeypatch):
    from smsdem.calibrate import Targets, calibrate, tension_response

    # T/UCS follows the bond tensile strength to the power 0.5 only: the fixed point assumed
    # (power 1, damped) would need 8 trials to close a factor 2 to 5 %; the measured response, 4.
    synthetic_lab(monkeypatch, sd.BLACK, response=0.5)
    result = calibrate(sd.BLACK, Targets(ucs_pa=30e6, tensile_strength_pa=6e6, young_modulus_pa=10e9), trials=5,
                       progress=False)
    assert result.message == "all targets met" and len(result.trials) == 4, result.message
    assert tension_response(result.trials) == pytest.approx(0.5)
    assert result.rock.bond.tensile_strength / sd.BLACK.bond.tensile_strength == pytest.approx(4.0, rel=0.05 / 0.5)


def test_the_tension_response_is_not_measured_across_a_move_of_phi_b():
    from smsdem.calibrate import tension_response

    def trial(tension, phi_b, ratio):
        return {"tension": tension, "bond_friction_angle": phi_b, "ucs_pa": 30e6, "tensile_strength_pa": ratio * 30e6}

    # phi_b fell 9 degrees while the tension factor fell: T/UCS rose, but by phi_b, not tension.
    assert tension_response([trial(1.0, 35.0, 0.144), trial(0.88, 26.0, 0.148)]) is None
    # Across the earlier trial at the same phi_b, the tension factor's own response.
    history = [trial(1.0, 26.2, 0.150), trial(0.9, 35.0, 0.160), trial(0.8, 26.0, 0.150 * 0.8**0.5)]
    assert tension_response(history) == pytest.approx(0.5)


def test_a_tension_lever_that_moves_nothing_is_held_and_named(monkeypatch):
    from smsdem.calibrate import DAMPING, TENSION_RESPONSE_MIN, Targets, calibrate, tension_response

    # The white rock's stall: lowering the bond tensile strength weakens the UCS as much as T.
    synthetic_lab(monkeypatch, sd.BLACK, response=0.0, ucs_response=0.5)
    result = calibrate(sd.BLACK, Targets(ucs_pa=30e6, tensile_strength_pa=1.5e6, young_modulus_pa=10e9), trials=6,
                       progress=False)
    tensions = [t["tension"] for t in result.trials]
    assert tensions[0] == 1.0 and tensions[1] < 0.7, "the first step is the fixed point's"
    assert tensions[2:] == [tensions[1]] * 4, "then held: T/UCS did not move"
    assert abs(tension_response(result.trials)) < 1e-12 < TENSION_RESPONSE_MIN
    assert "tensile_strength_pa by +" in result.message and f"; the tension factor was held at {0.5**DAMPING:.3g}: " in result.message
    assert "Rock.bond_gap" in result.message
    # Held, the strength lever brings the UCS back; T/UCS stays twice the target's.
    last = result.trials[-1]
    assert last["ucs_pa"] == pytest.approx(30e6, rel=0.05) and last["tensile_strength_pa"] == pytest.approx(3e6, rel=0.05)


def test_a_friction_angle_target_adds_biaxial_tests_and_the_cohesion_table_2_derives(tmp_path):
    from smsdem.calibrate import DISKS_PER_SPECIMEN, Targets, calibrate

    targets = Targets(ucs_pa=33.73e6, tensile_strength_pa=3.84e6, young_modulus_pa=9.85e9, cohesion_pa=9.31e6,
                      friction_angle_deg=32.19)
    result = calibrate("black", targets, trials=1, width=0.0125, height=0.025, diameter=0.0125, seed=1, specimens=2,
                       progress=False)
    trial = result.trials[0]
    # Each value is the mean over the packings with seeds 1 and 2, each measured as alone.
    alone = [lab.uniaxial_compression(sd.BLACK, width=0.0125, height=0.025, seed=k).ucs_pa for k in (1, 2)]
    assert trial["ucs_pa_by_specimen"] == alone and trial["ucs_pa"] == pytest.approx(sum(alone) / 2)
    # The tensile strength is the mean over DISKS_PER_SPECIMEN disks a specimen (seeds 1 to 8), each as alone.
    assert trial["tensile_strength_pa_by_specimen"][-1] == lab.brazilian(sd.BLACK, diameter=0.0125, seed=8).tensile_strength_pa
    assert len(trial["tensile_strength_pa_by_specimen"]) == 2 * DISKS_PER_SPECIMEN
    # The search starts from the rock's own bond friction angle.
    assert trial["bond_friction_angle"] == sd.BLACK.bond.friction_angle == result.rock.bond.friction_angle
    assert 0 < trial["friction_angle_deg"] < 90 and trial["envelope_cohesion_pa"] > 0
    # Table 2's cohesion: the line of slope phi through the uniaxial strength.
    assert trial["cohesion_pa"] == pytest.approx(strength.mohr_coulomb_cohesion(trial["ucs_pa"], trial["friction_angle_deg"]))
    assert set(result.errors) == set(targets.wanted())
    with pytest.raises(ValueError, match="confining: a cohesion or friction-angle target needs biaxial tests at two"):
        calibrate(sd.BLACK, targets, trials=1, confining=(5e6,), progress=False)
    with pytest.raises(ValueError, match="specimens: a whole number >= 1"):
        calibrate(sd.BLACK, targets, trials=1, specimens=0, progress=False)
    with pytest.raises(ValueError, match="disks: a whole number >= 1 of Brazilian disks"):
        calibrate(sd.BLACK, targets, trials=1, disks=0, progress=False)
    # Refused before the packing, which is most of a one-trial search's time.
    for bad, said in ((dict(trials=2.5), "trials: a whole number >= 1 of trials to spend, got 2.5"),
                      (dict(trials="3"), "trials: a whole number >= 1 of trials to spend, got '3'"),
                      (dict(seed=-1), "seed: a whole number >= 0 (the first packing's), got -1"),
                      (dict(start="granite"), "rock: one of black, paper-black, paper-white, white, a rock file")):
        with pytest.raises(ValueError, match="^" + re.escape(said)):
            calibrate(**{"start": sd.BLACK, "targets": targets, "trials": 1, "progress": False, **bad})


class _ScriptedTest:
    """A stand-in for a simulation under a platen: each step gives the next load and the cracks so
    far, each at a distance from the specimen's centre (m)."""

    def __init__(self, loads, cracks):
        self.script, self.k = list(zip(loads, cracks)), -1
        self.cracks = self._log([])

    @staticmethod
    def _log(distances):
        log = np.zeros(len(distances), dtype=[("mode", object), ("x", float), ("y", float)])
        log["mode"], log["x"] = "tensile", distances
        return log

    def step(self, n):
        self.k += 1
        cracks = self.script[self.k][1]
        self.cracks = self._log(cracks if isinstance(cracks, list) else [0.0] * cracks)

    def measure(self):
        return 1e-4 * (self.k + 1), self.script[self.k][0], 0.0


def test_a_load_drop_with_no_bond_broken_is_settling_not_failure():
    # The load falls below half at the third record with no crack (a particle slipping under a platen),
    # rises past it, and falls again once bonds break: the test stops only at the second drop.
    sim = _ScriptedTest(loads=[1.0, 2.0, 0.8, 3.0, 4.0, 1.5, 9.0], cracks=[0, 0, 0, 0, 2, 5, 5])
    strain, load, _, tensile, _ = lab_loading.load_to_failure(sim, 1, sim.measure, 0.5, 1.0, False)
    assert list(load) == [1.0, 2.0, 0.8, 3.0, 4.0, 1.5] and load.max() == 4.0 and tensile[-1] == 5


def test_a_brazilian_drop_with_bonds_broken_only_under_a_jaw_is_seating_not_the_split():
    # Cracks 10 mm from the centre of a 25 mm disk (under a jaw) drop the load by more than half;
    # it climbs past that peak and drops again with a crack at the centre: the test stops there,
    # its peak the split's.
    near_jaw, centre = [0.010] * 3, [0.010] * 3 + [0.001]
    sim = _ScriptedTest(loads=[1.0, 2.0, 0.5, 3.0, 4.0, 1.0, 9.0], cracks=[0, 0, near_jaw, near_jaw, near_jaw, centre, centre])

    def split(cracks):
        return bool((np.hypot(cracks["x"], cracks["y"]) < 0.25 * 0.025).any())

    strain, load, _, tensile, _ = lab_loading.load_to_failure(sim, 1, sim.measure, 0.5, 1.0, False, split)
    assert list(load) == [1.0, 2.0, 0.5, 3.0, 4.0, 1.0] and tensile[-1] == 4


def test_lab_values_takes_a_rock_s_name_and_counts_its_tests_as_they_end(monkeypatch, capsys):
    from smsdem import calibrate as cal

    # The tests themselves stand in (a constant each): what is checked is the count and the means.
    monkeypatch.setattr(cal, "_compression", lambda rock, s, speed: {"ucs_pa": 30e6, "young_modulus_pa": 9e9})
    monkeypatch.setattr(cal, "_splitting", lambda rock, d, speed: {"tensile_strength_pa": 3e6})
    monkeypatch.setattr(cal, "_peaks", lambda rock, s, speed, confining: {"peak_stress_pa": [30e6 + 4 * c for c in confining]})
    got = cal.lab_values("black", seeds=(1,), width=0.0125, height=0.025, diameter=0.0125, confining=(2e6, 5e6),
                         progress=True)
    said = capsys.readouterr().out
    # One uniaxial test, four disks and two biaxial tests.
    assert "lab tests of black: 7 of 7 done" in said and "lab tests of black: 1 of 7 done" in said
    assert (got["ucs_pa"], got["tensile_strength_pa"]) == (30e6, 3e6)
    assert got["friction_angle_deg"] == pytest.approx(math.degrees(math.asin(3 / 5)))  # N_phi = 4


def test_a_search_that_only_moves_away_returns_its_start_and_says_so(monkeypatch):
    from smsdem import calibrate as cal

    # A rock whose UCS falls as its bonds strengthen (as one packing's scatter can make it seem).
    def measure(rock, specimens, disks, platen_speed, confining, executor, status=None):
        ucs = 30e6 * sd.BLACK.bond.cohesion / rock.bond.cohesion
        return {"young_modulus_pa": 10e9, "ucs_pa": ucs, "tensile_strength_pa": 0.1 * ucs}

    monkeypatch.setattr(cal, "_measure", measure)
    monkeypatch.setattr(cal, "Specimen", mock.Mock())
    result = cal.calibrate(sd.BLACK, cal.Targets(ucs_pa=45e6, tensile_strength_pa=4.5e6, young_modulus_pa=10e9), trials=3,
                           platen_speed="50mm/s", progress=False)
    assert json.loads(json.dumps(result.summary()))["platen_speed_m_per_s"] == 0.05, "SI, and JSON's"
    worst = [t["worst_relative_error"] for t in result.trials]
    assert worst[0] < worst[1] < worst[2] and result.best_trial == 0 and result.achieved["ucs_pa"] == 30e6
    assert result.message.startswith("missed ucs_pa by -33.3 %") and "; no trial improved on the start (worst errors " \
        f"{', '.join(f'{100 * w:.0f}' for w in worst)} %), which is returned" in result.message


def test_elastic_values_read_on_a_cracking_specimen_are_said_to_be_so():
    # A user's stiff rock with weak soft bonds: a quarter of its bonds broke before half the peak,
    # and its Poisson's ratio came out 2.9, in a summary that said nothing.
    weak = sd.Rock(name="weak", density=2700.0, contact=sd.LinearContact(modulus=25e9, stiffness_ratio=1.5),
                   bond=sd.ParallelBond(modulus=25e9, tensile_strength=30e6, cohesion=60e6, stiffness_ratio=1.5,
                                        friction_angle=30.0), soft_fraction=0.4)
    with pytest.warns(RuntimeWarning, match=r"^\d+ of the specimen's \d+ bonds \(\d+ %\) had broken by half the peak"):
        u = lab.uniaxial_compression(weak, width=0.0125, height=0.025, seed=0)
    assert not -1 < u.poisson_ratio < 1
    assert any(w.startswith("poisson_ratio ") for w in u.summary()["warnings"])
    sound = lab.uniaxial_compression(sd.PAPER_BLACK, width=0.0125, height=0.025, seed=1)
    assert sound.summary()["warnings"] == [] and 0 < sound.poisson_ratio < 0.5
