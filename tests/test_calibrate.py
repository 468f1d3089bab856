"""The calibration search: its levers, its record of every trial, its targets and what it says
of a search that misses (smsdem.calibrate)."""


import json
import math
import re
from unittest import mock

import pytest

import smsdem as sd
from conftest import assert_plain
from smsdem import lab, strength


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
    # The uncalibrated start is 20 times too weak (it is Table 3's rock); three damped trials move
    # the UCS up at each, past half the target (two thirds of it here).
    ucs = [t["ucs_pa"] for t in lines]
    assert ucs[0] < 0.1 * targets.ucs_pa and ucs == sorted(ucs) and ucs[-1] > 0.5 * targets.ucs_pa, ucs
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
    assert trial["tensile_strength_pa_by_disk"][-1] == lab.brazilian(sd.BLACK, diameter=0.0125, seed=8).tensile_strength_pa
    assert len(trial["tensile_strength_pa_by_disk"]) == 2 * DISKS_PER_SPECIMEN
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


def test_lab_values_takes_a_rock_s_name_and_counts_its_tests_as_they_end(monkeypatch, capsys):
    from smsdem import calibrate as cal

    # The tests themselves stand in (a constant each): what is checked is the count and the means.
    monkeypatch.setattr(cal, "_compression", lambda rock, s, speed: {"ucs_pa": 30e6, "young_modulus_pa": 9e9})
    monkeypatch.setattr(cal, "_splitting", lambda rock, d, speed: {"tensile_strength_pa": 3e6})
    monkeypatch.setattr(cal, "_peaks", lambda rock, s, speed, confining: {"peak_stress_pa": [30e6 + 4 * c for c in confining]})
    got = cal.lab_values("black", seeds=(1,), width=0.0125, height=0.025, diameter=0.0125, confining=(2e6, 5e6),
                         progress=True)
    said = capsys.readouterr().err
    # One uniaxial test, four disks and two biaxial tests.
    assert "lab tests of black: 7 of 7 done" in said and "lab tests of black: 1 of 7 done" in said
    assert (got["ucs_pa"], got["tensile_strength_pa"]) == (30e6, 3e6)
    assert got["friction_angle_deg"] == pytest.approx(math.degrees(math.asin(3 / 5)))  # N_phi = 4


def test_lab_values_refuses_a_bad_platen_speed_before_packing(monkeypatch):
    from smsdem import calibrate as cal

    def packed(*args, **kw):
        raise AssertionError("a specimen was packed before the platen speed was checked")

    monkeypatch.setattr(cal.Specimen, "rectangle", packed)
    for bad, said in ((0.0, "platen_speed: must be > 0 (m/s), got 0.0"), (5.0, "platen_speed: 5 m/s is faster than a quasi-static")):
        with pytest.raises(ValueError, match="^" + re.escape(said)):
            cal.lab_values("black", platen_speed=bad)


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


def test_a_strength_only_bounded_from_below_holds_its_lever_and_is_never_taken_as_met(monkeypatch):
    import functools

    from smsdem import calibrate as cal

    # A uniaxial test stopped at 0.1 % of strain, still rising (BLACK's small specimen fails near 0.5 %).
    monkeypatch.setattr(cal, "uniaxial_compression", functools.partial(lab.uniaxial_compression, max_strain=1e-3))
    spec = sd.Specimen.rectangle(0.0125, 0.025, sd.BLACK, seed=1)
    bounded = cal._compression(sd.BLACK, spec, None)
    assert bounded["bounded"] == ["ucs_pa"] and bounded["ucs_pa"] > 0
    wanted = {"ucs_pa": 30e6, "tensile_strength_pa": 3e6, "young_modulus_pa": 10e9}
    for ucs, strength_moves in ((20e6, False), (45e6, True)):  # the bound below the target, then above it
        factors = {"stiffness": 1.0, "strength": 1.0, "tension": 1.0}
        got = {"ucs_pa": ucs, "tensile_strength_pa": 1e6, "young_modulus_pa": 10e9, "bounded": ["ucs_pa"]}
        cal._step(factors, [{**factors, **got}], wanted)
        assert factors["tension"] == 1.0, "T/UCS is not known with the UCS bounded"
        assert (factors["strength"] == pytest.approx((30 / 45) ** cal.DAMPING)) if strength_moves else (factors["strength"] == 1.0)
    # Nor does a bounded trial measure the tension lever's response.
    whole = {"tension": 1.0, "ucs_pa": 30e6, "tensile_strength_pa": 3e6}
    assert cal.tension_response([whole, {**whole, "tension": 0.5, "tensile_strength_pa": 1e6, "bounded": ["ucs_pa"]}]) is None
    assert cal.tension_response([{**whole, "bounded": ["tensile_strength_pa"]}, {**whole, "tension": 0.5}]) is None

    # A rock too soft to fail within the tests' strain: its UCS only bounded until the stiffness
    # lever brings E up, the bounded trials never taken as met, though their UCS is the target's.
    def measure(rock, specimens, disks, platen_speed, confining, executor, status=None):
        young = 5e9 * rock.contact.modulus / sd.BLACK.contact.modulus
        return {"young_modulus_pa": young, "ucs_pa": 30e6 * rock.bond.cohesion / sd.BLACK.bond.cohesion,
                "tensile_strength_pa": 3e6 * rock.bond.tensile_strength / sd.BLACK.bond.tensile_strength,
                "bounded": ["ucs_pa"] if young < 8e9 else []}

    monkeypatch.setattr(cal, "_measure", measure)
    monkeypatch.setattr(cal, "Specimen", mock.Mock())
    targets = cal.Targets(ucs_pa=30e6, tensile_strength_pa=3e6, young_modulus_pa=10e9)
    result = cal.calibrate(sd.BLACK, targets, trials=8, progress=False)
    assert result.trials[0]["bounded"] == ["ucs_pa"] and result.trials[1]["strength"] == 1.0, "held"
    assert result.message == "all targets met" and not result.achieved["bounded"] and result.best_trial > 0
    first = cal.calibrate(sd.BLACK, targets, trials=1, progress=False)
    assert first.message.startswith("missed young_modulus_pa by -50.0 %; trial 0's ucs_pa is only bounded: some of its")

    # Every lever held (E on its target, the UCS bounded below its own): the next trial would repeat
    # this one, and the search says so rather than spend its trials.
    monkeypatch.setattr(cal, "_measure", lambda rock, *a, **kw: {"young_modulus_pa": 10e9, "ucs_pa": 20e6,
                                                                 "tensile_strength_pa": 2e6, "bounded": ["ucs_pa"]})
    stuck = cal.calibrate(sd.BLACK, targets, trials=5, progress=False)
    assert len(stuck.trials) == 1 and "; the search stopped at trial 0: every lever was held" in stuck.message
    assert "no trial improved" not in stuck.message


def test_lab_values_are_set_beside_a_rock_s_own_lab_data_as_relative_errors():
    from smsdem.calibrate import Targets

    mine = Targets(ucs_pa=35e6, tensile_strength_pa=3.8e6, young_modulus_pa=10e9, friction_angle_deg=30.0)
    got = {"ucs_pa": 28e6, "tensile_strength_pa": 3.8e6, "young_modulus_pa": 11e9, "friction_angle_deg": float("nan")}
    assert mine.relative_errors(got) == pytest.approx({"ucs_pa": -0.2, "tensile_strength_pa": 0.0, "young_modulus_pa": 0.1,
                                                        "friction_angle_deg": math.inf})
    with pytest.raises(ValueError, match=r"^got: no friction_angle_deg among the values given \(ucs_pa, "):
        mine.relative_errors({k: v for k, v in got.items() if k != "friction_angle_deg"})
