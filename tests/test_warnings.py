"""What a cut's result warns of before its numbers are quoted (too short a cut, cracks that reach
further down than a cut's, force peaks closer than a grain apart), and a summary without the
numbers it does not have: Results built from arrays, no simulation."""

import numpy as np
import pytest

import smsdem as sd
from smsdem import analysis
from smsdem.cutting import Snapshot


def _result_with(snapshot_count=1):
    """A Result built from arrays (no simulation), for checks on the file format alone."""
    n = 4
    snap = Snapshot(time=0.0, distance=0.0, positions=np.zeros((n, 2)), velocities=np.zeros((n, 2)), pore_pressure=None,
                    boundary=None, fragment=np.arange(n), bond_intact=np.zeros(0, bool), cutter=np.eye(3)[:, :2])
    return sd.Result(case={"engage_distance_m": 0.0, "height_m": 0.01, "rock": "test", "ambient_pressure_pa": 0.0}, time=np.zeros(0),
                     distance=np.zeros(0), tool_force=np.zeros((0, 2)), cracks=np.zeros(0, sd.records.CRACK_DTYPE),
                     radii=np.full(n, 1e-3), soft=np.zeros(n, bool), fixed=np.array([1, 0, 0, 0], bool),
                     initial_positions=np.zeros((n, 2)), bond_pairs=np.zeros((0, 2), np.int64),
                     snapshots=[snap] * snapshot_count, run={"interrupted": False})


def test_an_empty_result_summarises_without_numbers_it_does_not_have():
    s = _result_with().summary()
    assert s["mean_force_n_per_m"] is None and s["mean_peak_force_n_per_m"] is None
    assert s["fragments"] == 3 and s["tensile_shear_ratio"] is None


def test_cracks_further_down_than_a_cut_s_are_told_before_the_cut_engaged_and_in_it():
    def result(crack_y, advance=0.001, depth=None):
        r = _result_with()
        r.case.update(engage_distance_m=0.003, height_m=0.01)
        if depth is not None:
            r.case["depth_m"] = depth
        r.time, r.distance, r.tool_force = np.array([0.0, 1.0]), np.array([0.0, 0.01]), np.zeros((2, 2))  # s, m: 1 cm/s
        r.cracks = np.zeros(1, sd.records.CRACK_DTYPE)
        r.cracks["time"], r.cracks["y"] = advance / 0.01, crack_y  # s (at `advance` m), m
        r.initial_positions[:, 1] = 0.01 - 1e-3  # the top grains' centres, one radius below the surface
        return r

    assert result(crack_y=0.006).reach_warning() is None  # 4 mm down a 10 mm block
    told = result(crack_y=0.004).reach_warning()
    assert told.startswith("the tool's first touch cracked the block 6.0 mm deep before the cut engaged (1 crack), in "
                           "a block 10.0 mm tall: more than halfway down it, towards its fixed base: the block's "
                           "size shapes the forces too")
    # A cut 3 mm deep in a 10 mm block: halfway down (5 mm) comes before 3 depths (9 mm).
    assert result(crack_y=0.004, depth=0.003).reach_warning().startswith(
        "the tool's first touch cracked the block 6.0 mm deep (2.0 cutting depths) before the cut engaged (1 crack), in a "
        "block 10.0 mm tall: more than halfway down it")
    assert result(crack_y=0.004).summary()["startup_crack_depth_m"] == pytest.approx(0.006)
    # A cut 1 mm deep: 4 mm down is 4 cutting depths, too far for a cut's damage in any block.
    assert result(crack_y=0.006, depth=0.001).reach_warning().startswith(
        "the tool's first touch cracked the block 4.0 mm deep (4.0 cutting depths) before the cut engaged")
    assert result(crack_y=0.0075, depth=0.001).reach_warning() is None  # 2.5 depths
    # The same crack once the cut has engaged (at 5 mm of advance): a tall block no longer hides it.
    engaged = result(crack_y=0.006, advance=0.005, depth=0.001)
    assert engaged.reach_warning().startswith("the engaged cut's cracks reach 4.0 mm down (4.0 cutting depths), in a block "
                                              "10.0 mm tall: deeper than the 3 cutting depths a cut's cracks reach on the "
                                              "paper's block at 0 MPa: the crack counts, chips and specific energy hold")
    assert engaged.summary()["engaged_crack_depth_m"] == pytest.approx(0.004)
    assert engaged.summary()["cracks_before_engagement"] == 0


def test_force_peaks_closer_than_a_grain_apart_are_told_to_be_ripples():
    def result(wavelength):
        r = _result_with()  # grains 2 mm across
        r.distance = np.linspace(0.0, 0.02, 2001)  # m: 10 um a record, engaged from 0
        r.time = r.distance / 1.0
        r.tool_force = np.zeros((len(r.distance), 2))
        r.tool_force[:, 0] = 1e4 * (1.0 + np.sin(2 * np.pi * r.distance / wavelength))  # N/m
        return r

    ripples = result(0.0005)  # 40 peaks in 20 mm: one per half millimetre
    assert len(ripples.peaks) == 40
    assert ripples.peaks_warning() == (
        "the force has 40 peaks in 20.0 mm of engaged cut, more than one per grain diameter (2.00 mm): most are "
        f"grains' ripples, not chips breaking off, and the mean peak force counts them ({analysis.PEAK_METHOD}, 10 kN/m)")
    assert ripples.peaks_warning() in ripples.summary()["warnings"]
    chips = result(0.005)  # one peak every 5 mm, 2.5 grains
    assert len(chips.peaks) == 4 and chips.peaks_warning() is None


def test_a_finished_cut_too_short_to_engage_says_where_it_would():
    r = _result_with()
    r.case.update(engage_distance_m=0.004, height_m=0.01)
    r.time, r.distance, r.tool_force = np.array([0.0, 1.0]), np.array([0.0, 0.002]), np.ones((2, 2))  # s, m, N/m
    told = ["no forces to average: the cut engages (the tool in the rock to its full depth) at 4.00 mm of advance "
            "and this run cuts 2.00 mm; cut further"]
    assert r.warnings() == told and r.summary()["warnings"] == told
    r.run["interrupted"] = True  # stopped early: it may yet go on, and says it was interrupted
    assert r.warnings() == []
    r.run["interrupted"] = False
    r.distance[-1] = 0.004
    assert r.summary()["mean_force_n_per_m"] == 1.0
    # Engaged over less than the cutting depth, the means are of a moment of the cut.
    r.case["depth_m"] = 0.003
    assert r.warnings() == ["the forces are averaged over 0.00 mm of engaged cut (from 4.00 mm of advance), less than "
                            "the cutting depth of 3.00 mm: the means are of a moment of one chip's cycle, not of the "
                            "cut; cut further"]
    r.distance[-1] = 0.007
    assert r.warnings() == []
    # A cut shallower than a grain (2 mm here) scrapes grains.
    r.case["depth_m"], r.distance[-1] = 0.0015, 0.006
    assert r.warnings() == ["the cutting depth of 1.5 mm is less than the rock's mean grain (2 mm across): the tool "
                            "scrapes single grains, and the forces are not those of a cut of the rock"]

