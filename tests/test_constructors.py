"""Every public constructor, given anything at all, builds or raises ValueError naming what is
wrong: never another exception, never a crash (property-based, with hypothesis)."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import smsdem as sd
from smsdem.case import Case

# Anything a user might pass: numbers of every size and sign, NaN and infinities, text with and
# without units, None, booleans, lists.
ANYTHING = st.one_of(
    st.none(), st.booleans(), st.integers(-10**12, 10**12), st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12), st.sampled_from(["20MPa", "15mm", "1m/s", "abc", "", "1e400", "-3", "0"]),
    st.lists(st.floats(allow_nan=True), max_size=3),
)
SETTINGS = settings(max_examples=60, deadline=None)


def builds_or_names(build, names):
    """`build()` succeeds, or raises ValueError whose message starts with one of `names`."""
    try:
        build()
    except ValueError as e:
        assert any(str(e).startswith(n) for n in names), str(e)


@SETTINGS
@given(modulus=ANYTHING, ratio=ANYTHING, friction=ANYTHING)
def test_linear_contact(modulus, ratio, friction):
    builds_or_names(lambda: sd.LinearContact(modulus=modulus, stiffness_ratio=ratio, friction=friction),
                    {"contact.modulus", "contact.stiffness_ratio", "contact.friction"})


@SETTINGS
@given(modulus=ANYTHING, tensile=ANYTHING, cohesion=ANYTHING, angle=ANYTHING, lam=ANYTHING)
def test_parallel_bond(modulus, tensile, cohesion, angle, lam):
    builds_or_names(
        lambda: sd.ParallelBond(modulus=modulus, tensile_strength=tensile, cohesion=cohesion, friction_angle=angle,
                                radius_multiplier=lam),
        {"bond.modulus", "bond.tensile_strength", "bond.cohesion", "bond.friction_angle", "bond.radius_multiplier"})


@SETTINGS
@given(m=ANYTHING, k=ANYTHING, mu=ANYTHING, h=ANYTHING, interval=ANYTHING, boundary=ANYTHING)
def test_pore_fluid(m, k, mu, h, interval, boundary):
    builds_or_names(
        lambda: sd.PoreFluid(biot_modulus=m, permeability=k, viscosity=mu, smoothing_length=h, interval=interval,
                             boundary=boundary),
        {"fluid.biot_modulus", "fluid.permeability", "fluid.viscosity", "fluid.smoothing_length", "fluid.interval",
         "fluid.boundary"})


@SETTINGS
@given(tip=ANYTHING, inclination=ANYTHING, depth=ANYTHING, speed=ANYTHING, friction=ANYTHING)
def test_cutter(tip, inclination, depth, speed, friction):
    builds_or_names(lambda: sd.Cutter.wedge(tip_angle=tip, inclination=inclination, depth=depth, speed=speed,
                                            friction=friction),
                    {"cutter.tip_angle", "cutter.inclination", "cutter.depth", "cutter.speed", "cutter.friction"})


@SETTINGS
@given(rock=ANYTHING, pressure=ANYTHING, speed=ANYTHING, scale=ANYTHING, distance=ANYTHING, seed=ANYTHING,
       permeability=ANYTHING)
def test_case(rock, pressure, speed, scale, distance, seed, permeability):
    values = {"rock": "black" if rock is None else rock, "pressure": pressure, "speed": speed, "scale": scale,
              "distance": distance, "seed": seed, "permeability": permeability}
    builds_or_names(lambda: Case.from_mapping({k: v for k, v in values.items() if v is not None}),
                    {"rock", "pressure", "speed", "scale", "distance", "seed", "permeability"})


@SETTINGS
@given(density=ANYTHING, damping=ANYTHING, dt=ANYTHING, pressure=ANYTHING, shift=st.floats(allow_nan=True))
def test_simulation_from_particles(density, damping, dt, pressure, shift):
    x = sd.hexagonal_lattice(4, 3, 0.5e-3)
    x[0, 0] += shift
    builds_or_names(
        lambda: sd.Simulation.from_particles(x, np.full(len(x), 0.5e-3), density=density, damping=damping, dt=dt,
                                             contact=sd.LinearContact(modulus=1e9), fluid=sd.SEAWATER,
                                             ambient_pressure=pressure),
        {"density", "damping", "dt", "ambient_pressure", "positions"})


def test_a_modulus_given_in_gpa_is_refused_with_a_hint():
    with pytest.raises(ValueError, match=r"contact.modulus: 3.5 Pa is implausibly small .*3.5 GPa is 3.5e9"):
        sd.LinearContact(modulus=3.5)


@SETTINGS
@given(density=ANYTHING, r_min=ANYTHING, r_max=ANYTHING, fraction=ANYTHING, factor=ANYTHING, rule=ANYTHING, gap=ANYTHING)
def test_rock(density, r_min, r_max, fraction, factor, rule, gap):
    builds_or_names(
        lambda: sd.Rock(name="r", density=density, contact=sd.BLACK.contact, bond=sd.BLACK.bond, r_min=r_min, r_max=r_max,
                        soft_fraction=fraction, soft_factor=factor, soft_rule=rule, bond_gap=gap),
        {"density", "r_min", "r_max", "soft_fraction", "soft_factor", "soft_rule", "bond_gap"})


# Sizes a user might mean, in m or by mistake in mm, with garbage besides; a valid shape is packed
# quickly (one stage of 10 steps), a huge one refused before any work.
SIZES = st.one_of(ANYTHING, st.floats(0.004, 0.012), st.sampled_from([15.0, 1e3, 1e9]))


@settings(max_examples=30, deadline=None)
@given(width=SIZES, height=SIZES, seed=ANYTHING, porosity=ANYTHING)
def test_specimen(width, height, seed, porosity):
    builds_or_names(lambda: sd.Specimen.rectangle(width, height, sd.BLACK, seed=seed, porosity=porosity, stages=1,
                                                  steps_per_stage=10),
                    {"outline", "seed", "porosity", "width", "height"})


_BLOCK = []


def small_block():
    if not _BLOCK:
        _BLOCK.append(sd.Specimen.rectangle(0.012, 0.006, sd.BLACK, seed=1))
    return _BLOCK[0]


@SETTINGS
@given(pressure=ANYTHING, backend=ANYTHING, damping=ANYTHING, settle=ANYTHING, spacing=ANYTHING, interval=ANYTHING,
       dt=ANYTHING, threads=ANYTHING)
def test_cutting_simulation(pressure, backend, damping, settle, spacing, interval, dt, threads):
    kw = {"ambient_pressure": pressure, "backend": backend, "damping": damping, "settle": settle, "record_spacing": spacing,
          "snapshot_interval": interval, "dt": dt, "threads": threads}
    builds_or_names(
        lambda: sd.Simulation(small_block(), sd.Cutter.wedge(depth=0.001), fluid=sd.SEAWATER,
                              **{k: v for k, v in kw.items() if v is not None}),
        set(kw))
