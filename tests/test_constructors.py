"""Every public constructor, given anything at all, builds or raises ValueError naming what is
wrong: never another exception, never a crash (property-based, with hypothesis).

Each argument is drawn, three times in four, from values a user could mean (which together must
build) and else from ANYTHING; a refusal must begin with the name of a parameter and name one whose
value came from ANYTHING, so that an error blaming the wrong argument fails."""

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
# Water pressures a user could mean, Pa: none, or from 1 kPa (less is refused as MPa typed for Pa).
PRESSURES = st.just(0.0) | st.floats(1e3, 30e6)


def either(valid, other=ANYTHING):
    """(True, a value from `valid`) three times in four, else (False, a value from `other`)."""
    return st.integers(0, 3).flatmap(lambda k: valid.map(lambda v: (True, v)) if k else other.map(lambda v: (False, v)))


def builds_or_names(build, drawn, prefix="", aliases=None, omit_none=False):
    """`build(**values)` succeeds, and must when every value of `drawn` ({name: (valid, value)}) is
    valid; else it raises ValueError whose message begins with parameter names (`prefix` + name, or
    a key of `aliases`, which maps a name the error uses to the parameters it stands for) and names
    at least one parameter whose value was not drawn valid. With `omit_none`, None leaves the
    parameter out (its default, which is valid)."""
    aliases = aliases or {}
    if omit_none:
        drawn = {k: (True, v) if v is None else (ok, v) for k, (ok, v) in drawn.items()}
    values = {k: v for k, (_, v) in drawn.items() if not (omit_none and v is None)}
    try:
        build(**values)
    except ValueError as e:
        message = str(e)
        suspects = {k for k, (ok, _) in drawn.items() if not ok}
        assert suspects, f"valid input refused: {message}"
        blamed = set()
        for name in message.split(":")[0].split(", "):
            if name in aliases:
                blamed |= aliases[name]
            else:
                assert name.startswith(prefix) and name[len(prefix):] in drawn, f"names no parameter: {message}"
                blamed.add(name[len(prefix):])
        mentioned = {k for k in suspects if prefix + k in message}
        assert blamed & suspects or mentioned, f"blames {sorted(blamed)}, none of them drawn invalid ({sorted(suspects)}): {message}"


@SETTINGS
@given(modulus=either(st.floats(1e8, 1e11)), stiffness_ratio=either(st.floats(0.1, 10)), friction=either(st.floats(0, 1)))
def test_linear_contact(**drawn):
    builds_or_names(sd.LinearContact, drawn, "contact.")


@SETTINGS
@given(modulus=either(st.floats(1e8, 1e11)), tensile_strength=either(st.floats(1e5, 1e8) | st.just(0.0)),
       cohesion=either(st.floats(1e5, 1e8) | st.just(0.0)), friction_angle=either(st.floats(0, 89)),
       radius_multiplier=either(st.floats(0.1, 2)))
def test_parallel_bond(**drawn):
    builds_or_names(sd.ParallelBond, drawn, "bond.")


@SETTINGS
@given(biot_modulus=either(st.floats(1e8, 1e10)), permeability=either(st.floats(0, 1e-12)), viscosity=either(st.floats(1e-4, 1e-2)),
       smoothing_length=either(st.floats(1e-4, 1e-2)), interval=either(st.integers(1, 20)),
       boundary=either(st.sampled_from(["divergence", "count"])))
def test_pore_fluid(**drawn):
    builds_or_names(sd.PoreFluid, drawn, "fluid.")


@SETTINGS
# Valid draws keep the clearance face above the floor: inclination >= 45 >= tip_angle / 2.
@given(tip_angle=either(st.floats(5, 90)), inclination=either(st.floats(45, 89)), depth=either(st.floats(1e-4, 0.05)),
       speed=either(st.floats(0.01, 10)), friction=either(st.floats(0, 1)))
def test_cutter(**drawn):
    builds_or_names(sd.Cutter.wedge, drawn, "cutter.")


@SETTINGS
@given(rock=either(st.sampled_from(["black", "white"])), pressure=either(PRESSURES | st.just("20MPa")),
       speed=either(st.floats(0.1, 5)), scale=either(st.floats(0.05, 1)), distance=either(st.floats(1e-3, 0.0127)),
       seed=either(st.integers(0, 1000)), permeability=either(st.floats(0, 1e-12)))
def test_case(**drawn):
    builds_or_names(lambda **v: Case.from_mapping(v), drawn, omit_none=True)


@SETTINGS
@given(density=either(st.floats(1000, 5000)), damping=either(st.floats(0, 0.9)), dt=either(st.none() | st.floats(1e-9, 1e-7)),
       ambient_pressure=either(PRESSURES),
       shift=either(st.floats(-1e-5, 1e-5), st.floats(allow_nan=True, allow_infinity=True)))
def test_simulation_from_particles(shift, **drawn):
    def build(shift, **kw):
        x = sd.hexagonal_lattice(4, 3, 0.5e-3)
        x[0, 0] += shift
        return sd.Simulation.from_particles(x, np.full(len(x), 0.5e-3), contact=sd.LinearContact(modulus=1e9),
                                            fluid=sd.SEAWATER, **kw)

    # One particle moved by a shift, m: a huge or non-finite one is a bad positions array.
    builds_or_names(build, {"shift": shift, **drawn}, aliases={"positions": {"shift"}})


def test_a_modulus_given_in_gpa_is_refused_with_a_hint():
    with pytest.raises(ValueError, match=r"contact.modulus: 3.5 Pa is implausibly small .*3.5 GPa is 3.5e9"):
        sd.LinearContact(modulus=3.5)


@SETTINGS
@given(density=either(st.floats(1000, 5000)), r_min=either(st.floats(1e-4, 4e-4)), r_max=either(st.floats(5e-4, 1e-3)),
       soft_fraction=either(st.floats(0, 1)), soft_factor=either(st.floats(0, 1, exclude_min=True)),
       soft_rule=either(st.sampled_from(["either", "both"])), bond_gap=either(st.floats(0, 1e-4)))
def test_rock(**drawn):
    builds_or_names(lambda **v: sd.Rock(name="r", contact=sd.BLACK.contact, bond=sd.BLACK.bond, **v), drawn)


# Sizes a user might mean, else what it refuses: no number, too small for the grains (a length in m
# given in km), too large to pack (in mm given as m: 1e9), not finite. A large packable size is not
# drawn, for it packs for real (15 m by 6 mm is 130,000 disks). BLACK's largest disks need 6 mm
# (four diameters) each way.
SIZES = either(st.floats(0.006, 0.012), st.none() | st.booleans() | st.text(max_size=6) | st.lists(st.floats(), max_size=2)
               | st.sampled_from([1e9, 1e12, 1e-6, 0.0, -0.01, float("nan"), float("inf")]))


@settings(max_examples=30, deadline=None)
@given(width=SIZES, height=SIZES, seed=either(st.integers(0, 100)), porosity=either(st.floats(0.12, 0.2)))
def test_specimen(**drawn):
    builds_or_names(lambda width, height, **v: sd.Specimen.rectangle(width, height, sd.BLACK, stages=2, steps_per_stage=100, **v),
                    drawn, aliases={"outline": {"width", "height"}})


_BLOCK = []


def small_block():
    if not _BLOCK:
        _BLOCK.append(sd.Specimen.rectangle(0.012, 0.006, sd.BLACK, seed=1))
    return _BLOCK[0]


@SETTINGS
@given(ambient_pressure=either(PRESSURES), backend=either(st.just("cpu")), damping=either(st.floats(0, 0.9)),
       settle=either(st.floats(0, 1e-3)), record_spacing=either(st.floats(1e-6, 1e-4)),
       snapshot_interval=either(st.floats(1e-4, 1e-2)), dt=either(st.floats(1e-9, 1e-8)), threads=either(st.integers(1, 2)))
def test_cutting_simulation(**drawn):
    builds_or_names(lambda **v: sd.Simulation(small_block(), sd.Cutter.wedge(depth=0.001), fluid=sd.SEAWATER, **v),
                    drawn, omit_none=True)
