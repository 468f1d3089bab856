"""Contact and bond laws as the user names them (physics.md section 1), validated when built.

Every parameter is in SI units; the docstrings give each unit. Forces are per metre of thickness.
"""

from __future__ import annotations

import json
import math
import tomllib
import warnings
from collections.abc import Mapping
from dataclasses import MISSING, asdict, dataclass, field, fields
from pathlib import Path

from . import _validate as check
from .backend import callers_level


@dataclass(frozen=True)
class LinearContact:
    """Linear contact with Coulomb friction (PFC "linear" model).

    Parameters
    ----------
    modulus : float
        Effective modulus E*, Pa. Normal stiffness kn = A E*/L, with A = 2 min(R_i, R_j) t and
        L = R_i + R_j for two disks (A = 2 R t, L = R against a wall).
    stiffness_ratio : float
        Normal-to-shear stiffness ratio kn/ks, dimensionless.
    friction : float
        Coulomb friction coefficient mu, dimensionless: |Fs| <= mu Fn.
    """

    modulus: float
    stiffness_ratio: float = 1.0
    friction: float = 0.5

    def __post_init__(self):
        object.__setattr__(self, "modulus", check.pascals("contact.modulus", self.modulus))
        object.__setattr__(self, "stiffness_ratio", check.positive("contact.stiffness_ratio", self.stiffness_ratio, "-"))
        object.__setattr__(self, "friction", check.non_negative("contact.friction", self.friction, "-"))


@dataclass(frozen=True)
class ParallelBond:
    """Parallel bond (Potyondy & Cundall 2004, PFC "linearpbond"), in 2D.

    A bond of radius Rb = radius_multiplier * min(R_i, R_j) has area Ab = 2 Rb t and inertia
    Ib = (2/3) Rb^3 t. It breaks in tension when Fn/Ab + moment_factor |M| Rb/Ib reaches
    `tensile_strength`, else in shear when |Fs|/Ab reaches cohesion - sigma_n tan(friction_angle).

    Parameters
    ----------
    modulus : float
        Bond effective modulus Eb*, Pa; normal stiffness per area kbn = Eb*/(R_i + R_j).
    tensile_strength : float
        Tensile strength sigma_c, Pa.
    cohesion : float
        Shear strength at zero normal stress c, Pa.
    stiffness_ratio : float
        kbn/kbs, dimensionless.
    friction_angle : float
        Bond friction angle phi_b, degrees, in [0, 90); 0 gives a constant shear strength.
    radius_multiplier : float
        lambda, dimensionless.
    moment_factor : float
        beta, the weight of the bending moment in the tensile stress, dimensionless, in [0, 1]
        (PFC's pb_mcf).
    """

    modulus: float
    tensile_strength: float
    cohesion: float
    stiffness_ratio: float = 1.0
    friction_angle: float = 0.0
    radius_multiplier: float = 1.0
    moment_factor: float = 1.0

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "modulus", check.pascals("bond.modulus", self.modulus))
        strength = dict(allow_zero=True, meant=("MPa",))  # a strength typed in MPa, not GPa
        set_(self, "tensile_strength", check.pascals("bond.tensile_strength", self.tensile_strength, **strength))
        set_(self, "cohesion", check.pascals("bond.cohesion", self.cohesion, **strength))
        set_(self, "stiffness_ratio", check.positive("bond.stiffness_ratio", self.stiffness_ratio, "-"))
        set_(self, "friction_angle", check.in_range("bond.friction_angle", self.friction_angle, 0.0, 90.0, "degrees"))
        if 0.0 < self.friction_angle < math.pi / 2:  # a bond's is 0 or tens of degrees; in radians, under pi/2
            warnings.warn(f"bond.friction_angle: {self.friction_angle:g} degrees, which as radians would be "
                          f"{math.degrees(self.friction_angle):.3g} degrees: the angle is taken in degrees",
                          RuntimeWarning, stacklevel=callers_level())
        set_(self, "radius_multiplier", check.positive("bond.radius_multiplier", self.radius_multiplier, "-"))
        set_(self, "moment_factor", check.in_range("bond.moment_factor", self.moment_factor, 0.0, 1.0, "-", hi_open=False))

    @property
    def tan_friction(self) -> float:
        """tan(friction_angle), dimensionless."""
        return math.tan(math.radians(self.friction_angle))


#: PFC2D's linearpbond property names, and the rock file's keys that hold them (the same laws:
#: kn = A E*/L, kbn = Eb*/L, strengths as stresses; physics.md section 1).
PFC_NAMES = {"emod": "contact.modulus", "kratio": "contact.stiffness_ratio", "fric": "contact.friction",
             "pb_emod": "bond.modulus", "pb_kratio": "bond.stiffness_ratio", "pb_ten": "bond.tensile_strength",
             "pb_coh": "bond.cohesion", "pb_fa": "bond.friction_angle (degrees)", "pb_rmul": "bond.radius_multiplier",
             "pb_mcf": "bond.moment_factor", "dens": "density"}


@dataclass(frozen=True)
class Rock:
    """A bonded-particle rock: its laws, density, grain sizes and mixed-bond model.

    Parameters
    ----------
    name : str
    density : float
        Particle density, kg/m^3, 100 to 30,000 (a value under 100 is refused as g/cm^3).
    contact : LinearContact
    bond : ParallelBond
    r_min, r_max : float
        Particle radii are uniform in [r_min, r_max], m.
    soft_fraction : float
        Fraction of particles that are soft, dimensionless; default 0, every bond hard. The paper's
        mixed bonds are 0.4 (PAPER_BLACK, PAPER_WHITE), the calibrated presets' 0.6: with the
        default soft_factor and rule, 0.4 makes about two bonds in three 20 times weaker.
    soft_factor : float
        Strength factor of a soft bond (the paper: 0.05), dimensionless, in (0, 1].
    soft_rule : str
        Which bonds are soft: "either" (touching a soft particle, physics.md's reading of the paper)
        or "both" (joining two soft particles).
    bond_gap : float
        Pairs closer than this (surface gap, m, at most 2 r_max) are bonded when a specimen is made.
    macro : dict or None
        What the rock achieved in the virtual lab tests, for a calibrated preset (else empty; None
        is read as empty): keys
        ucs_pa, tensile_strength_pa, young_modulus_pa (Pa); friction_angle_deg (degrees, the slope
        of the biaxial peaks); cohesion_pa (Pa, from the UCS and that slope, as the paper's Table 2
        derives its c); envelope_cohesion_pa (Pa, from the biaxial peaks' intercept). They are
        the values of these micro parameters (every field but the name): a rock made from a preset
        with other micro parameters (`dataclasses.replace(BLACK, bond=...)`) drops them with a
        warning, unless it is given its own (smsdem.calibrate.lab_values measures them); a
        calibration's rock carries what its best trial measured.
    """

    name: str
    density: float
    contact: LinearContact
    bond: ParallelBond
    r_min: float = 0.5e-3
    r_max: float = 0.75e-3
    soft_fraction: float = 0.0
    soft_factor: float = 0.05
    soft_rule: str = "either"
    bond_gap: float = 2.5e-5
    macro: dict = field(default_factory=dict, compare=False)

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "density", check.density("density", self.density))
        set_(self, "r_min", check.small_length("r_min", self.r_min, "grain's radius"))
        set_(self, "r_max", check.small_length("r_max", self.r_max, "grain's radius"))
        if self.r_max < self.r_min:
            raise ValueError(f"r_max: must be >= r_min ({self.r_min} m), got {self.r_max} m")
        set_(self, "soft_fraction", check.in_range("soft_fraction", self.soft_fraction, 0.0, 1.0, "-", hi_open=False))
        set_(self, "soft_factor", check.in_range("soft_factor", self.soft_factor, 0.0, 1.0, "-", lo_open=True, hi_open=False))
        set_(self, "bond_gap", check.gap_within_a_grain("bond_gap", check.non_negative("bond_gap", self.bond_gap, "m"),
                                                        2.0 * self.r_max))
        if self.soft_rule not in ("either", "both"):
            raise ValueError(f'soft_rule: "either" or "both", got {self.soft_rule!r}')
        set_(self, "macro", _LabValues.of(self))

    def to_dict(self) -> dict:
        """The rock's fields, its laws' as tables of theirs, and the micro parameters its lab values
        were measured with (`MEASURED_WITH`): what `save` writes and `from_dict` reads."""
        out = {**asdict(self), "macro": dict(self.macro)}
        if self.macro:
            out[MEASURED_WITH] = asdict(self, dict_factory=lambda kv: {k: v for k, v in kv if k not in ("name", "macro")})
        return out

    @classmethod
    def from_dict(cls, values: Mapping, source: str = "rock") -> Rock:
        """A rock from a mapping of its fields (SI numbers or text with units), `contact` and
        `bond` mappings of their laws' fields; unknown keys are refused, naming them and `source`.
        Lab values (macro) measured with other micro parameters than the rock's (a file edited
        since it was saved) are dropped with a warning, as `dataclasses.replace` drops them."""
        values = dict(values)
        measured = values.pop(MEASURED_WITH, None)
        if isinstance(measured, Mapping) and isinstance(values.get("macro"), Mapping) and values["macro"]:
            values["macro"] = _LabValues(values["macro"])
            values["macro"].micro = _micro(cls.from_dict({"name": "", **measured}, f"{source}: {MEASURED_WITH}"))
        tables = (("", cls), ("contact.", LinearContact), ("bond.", ParallelBond))
        unknown, known = [], []
        for key, law in tables:  # every table's unknown keys at once
            given = values if not key else values.get(key[:-1])
            if not isinstance(given, Mapping):
                continue  # refused below, by name
            extra = sorted(set(given) - {f.name for f in fields(law)})
            if extra:
                unknown += [key + k for k in extra]
                known += [key + f.name for f in fields(law)]
        if unknown:
            pfc = [f"{k} is {PFC_NAMES[k.rsplit('.', 1)[-1]]}" for k in unknown if k.rsplit(".", 1)[-1] in PFC_NAMES]
            said = f"; PFC's names: {', '.join(pfc)}" if pfc else ""
            raise ValueError(f"{source}: unknown keys {', '.join(unknown)} (known: {', '.join(known)}){said}")
        for key, law in tables:
            given = values if not key else values.get(key[:-1])
            if key and not isinstance(given, Mapping):
                raise ValueError(f"{source}: {key[:-1]} must be a table of the {law.__name__}'s fields "
                                 f"({', '.join(f.name for f in fields(law))}), got {given!r}")
            missing = [f.name for f in fields(law) if f.name not in given and f.default is MISSING
                       and f.default_factory is MISSING]
            if missing:
                raise ValueError(f"{source}: no {', '.join(key + k for k in missing)} given")
        try:
            return cls(**{**values, "contact": LinearContact(**values["contact"]), "bond": ParallelBond(**values["bond"])})
        except (TypeError, ValueError) as e:  # a field's own check, named where it was read
            raise ValueError(f"{source}: {e}") from None

    @classmethod
    def load(cls, path) -> Rock:
        """A rock file: JSON as `save` writes it, or TOML with the same keys (the laws as [contact]
        and [bond] tables); its name is the file's stem where it gives none."""
        path = Path(path)
        try:
            with open(path, "rb") as f:
                values = tomllib.load(f) if path.suffix.lower() == ".toml" else json.load(f)
        except (OSError, ValueError) as e:  # unreadable, or not TOML / JSON
            raise ValueError(f"rock: cannot read the rock file {path} ({e})") from None
        if not isinstance(values, Mapping):
            raise ValueError(f"rock: {path} holds no table of a rock's fields")
        return cls.from_dict({"name": path.stem, **values}, source=str(path))

    def save(self, path) -> Path:
        """Write the rock as JSON to `path` (a .json file; `Rock.load` and `--rock FILE` read it):
        its micro parameters and what it achieved in the lab tests (macro)."""
        path = Path(path)
        if path.suffix.lower() != ".json":
            raise ValueError(f"path: a rock is saved as JSON, to a .json file, got {path}")
        path.write_text(json.dumps(self.to_dict(), indent=2) + "\n")
        return path


#: The key of a rock file's micro parameters that its lab values were measured with.
MEASURED_WITH = "macro_measured_with"


def _micro(rock: Rock) -> dict:
    """A rock's micro parameters: every field but its name and lab values."""
    return {f.name: getattr(rock, f.name) for f in fields(rock) if f.name not in ("name", "macro")}


class _LabValues(dict):
    """A rock's macro values and the micro parameters they were measured with, so that a copy of
    the rock with other micro parameters (dataclasses.replace passes the same dict on) can tell
    that they are not its own."""

    micro: dict | None = None

    @classmethod
    def of(cls, rock: Rock) -> _LabValues:
        """`rock.macro` tied to `rock`'s micro parameters; empty, with a warning, where it was
        measured with others. A plain dict is taken as the rock's own."""
        micro = _micro(rock)
        if rock.macro is None:
            values = {}
        elif isinstance(rock.macro, Mapping):
            # Text as a file may give it ("34MPa": Pa for *_pa, degrees for *_deg) as numbers; a
            # number stays as it is (nan or None: not measured, as a calibration may leave phi).
            unit = lambda k: "Pa" if k.endswith("_pa") else "degrees" if k.endswith("_deg") else "-"  # noqa: E731
            values = {k: check.number(f"macro.{k}", v, unit(k)) if isinstance(v, str) else v for k, v in rock.macro.items()}
        else:
            raise TypeError(f"macro: a dict of lab values (keys such as ucs_pa), got {type(rock.macro).__name__}")
        measured = getattr(rock.macro, "micro", None) or micro
        if values and measured != micro:
            changed = ", ".join(k for k in micro if measured.get(k) != micro[k])
            warnings.warn(f"rock {rock.name!r}: its lab values (macro) were measured with another {changed}; "
                          "they are dropped (smsdem.calibrate.lab_values measures this rock's)", stacklevel=callers_level())
            values = {}
        out = cls(values)
        out.micro = micro
        return out


#: The paper's Table 3 micro parameters for the black SMS sample, as printed (stiffness ratios read
#: as kratio = kratio_b, physics.md section 1). Not calibrated in this model; see smsdem.lab.
PAPER_BLACK = Rock(
    name="black (paper's Table 3)",
    density=3050.0,
    contact=LinearContact(modulus=3.5e9, stiffness_ratio=1.0, friction=0.5),
    bond=ParallelBond(modulus=34e9, tensile_strength=13.4e6, cohesion=9.8e6, stiffness_ratio=1.0),
    soft_fraction=0.4,
)

#: The paper's Table 3 micro parameters for the white SMS sample, as printed.
PAPER_WHITE = Rock(
    name="white (paper's Table 3)",
    density=3150.0,
    contact=LinearContact(modulus=1.2e9, stiffness_ratio=0.8, friction=0.5),
    bond=ParallelBond(modulus=5e9, tensile_strength=7.8e6, cohesion=6.8e6, stiffness_ratio=0.8),
    soft_fraction=0.4,
)

#: The paper's Table 2, the lab values of its two SMS samples (Pa and degrees), named as a Rock's
#: macro values are: what the presets are calibrated to and what cutting theory takes.
TABLE_2 = {
    "black": {"ucs_pa": 33.73e6, "tensile_strength_pa": 3.84e6, "young_modulus_pa": 9.85e9, "cohesion_pa": 9.31e6,
              "friction_angle_deg": 32.19},
    "white": {"ucs_pa": 20.57e6, "tensile_strength_pa": 2.25e6, "young_modulus_pa": 1.98e9, "cohesion_pa": 5.98e6,
              "friction_angle_deg": 29.67},
}

#: The black SMS sample calibrated in this model to the paper's Table 2 (UCS 33.73 MPa, tensile
#: strength 3.84 MPa, Young's modulus 9.85 GPa, cohesion 9.31 MPa, friction angle 32.19 deg), each
#: value the mean over three packings (seeds 0, 1, 2) of the paper's specimens (25 x 50 mm; biaxial at
#: 2, 5, 8, 10 MPa) and, for the tensile strength, over twelve 25 mm disks (seeds 0 to 11) between
#: the ISRM's jaws: UCS +1.5 %, T +1.4 %, E 0.0 %, c +2.5 %, phi -1.4 % (benchmarks/RESULTS.md, "The
#: BLACK preset over three packings", "A seating drop is not the split" and "How many disks measure
#: a tensile strength"). `smsdem.calibrate` found it from the earlier preset with the
#: bond gap widened to 0.3 mm, which raises UCS/T (a packing's bonds then reach past its nearest
#: neighbours), and the bond friction angle as the fourth lever; it was within 2.5 % while the
#: Brazilian test stopped at a jaw's seating drop, which measured two packings' tensile strength
#: low. The cohesion is Table 2's kind, c = UCS (1 - sin phi)/(2 cos phi). One packing's values
#: scatter about the mean: its UCS by 17 %, its tensile strength by 41 % (standard deviations over
#: packings 0-11; over those twelve the UCS is 31.95 MPa, -5.3 %).
BLACK = Rock(
    name="black",
    density=3050.0,
    contact=LinearContact(modulus=1054242103.3201448, stiffness_ratio=1.0, friction=0.5),
    bond=ParallelBond(modulus=10241209003.681408, tensile_strength=86062753.80064589, cohesion=446864526.7791531,
                      stiffness_ratio=1.0, friction_angle=20.824598360450903),
    soft_fraction=0.6,
    bond_gap=3e-4,
    macro={
        "ucs_pa": 34251649.550386466,
        "tensile_strength_pa": 3895726.8668725136,
        "young_modulus_pa": 9847959977.958578,
        "cohesion_pa": 9542800.872307409,
        "friction_angle_deg": 31.74540876704931,
        "envelope_cohesion_pa": 13028512.893547958,
    },
)

#: The white SMS sample calibrated in this model to the paper's Table 2 (UCS 20.57 MPa, tensile
#: strength 2.25 MPa, Young's modulus 1.98 GPa, cohesion 5.98 MPa, friction angle 29.67 deg),
#: measured as BLACK is (the mean over packings 0, 1, 2 of the paper's specimens and disks 0 to 11):
#: UCS +2.0 %, T -7.3 %, E -1.9 %, c +2.7 %, phi -1.2 % (benchmarks/RESULTS.md, "A seating drop is
#: not the split" and "How many disks measure a tensile strength"; calibrated on disks 0, 1, 2,
#: whose mean T was +0.7 %). One packing's UCS scatters by 22 %, one disk's T by 37 %. Table 2's
#: UCS/T of 9.1 needs a bond gap of 0.5 mm and bonds weak in tension: their cohesion is 8.7 times
#: their tensile strength. (At BLACK's structure scaled to its modulus the UCS fell 12 % short: the
#: white rock fails at three times the strain.)
WHITE = Rock(
    name="white",
    density=3150.0,
    contact=LinearContact(modulus=188637337.37495393, stiffness_ratio=1.0, friction=0.5),
    bond=ParallelBond(modulus=1832476991.6424098, tensile_strength=21941993.907058038, cohesion=191178610.01970494,
                      stiffness_ratio=1.0, friction_angle=25.481905174907002),
    soft_fraction=0.6,
    bond_gap=5e-4,
    macro={
        "ucs_pa": 20984985.991429158,
        "tensile_strength_pa": 2086470.9386767646,
        "young_modulus_pa": 1942978927.7303648,
        "cohesion_pa": 6142454.783928085,
        "friction_angle_deg": 29.30937291935306,
        "envelope_cohesion_pa": 8516890.045094913,
    },
)

#: The rocks the CLI and case files name: the calibrated black and white samples; "paper-black" and
#: "paper-white" are Table 3 as printed.
ROCKS = {"black": BLACK, "white": WHITE, "paper-black": PAPER_BLACK, "paper-white": PAPER_WHITE}


def rock_named(rock) -> Rock:
    """The Rock that `rock` stands for: a Rock, a name in ROCKS, a mapping of a Rock's fields, or
    the path of a rock file (.json or .toml, `Rock.load`)."""
    if isinstance(rock, Rock):
        return rock
    if isinstance(rock, str) and rock in ROCKS:
        return ROCKS[rock]
    if isinstance(rock, Mapping):
        return Rock.from_dict(rock)
    if isinstance(rock, (str, Path)) and Path(rock).suffix.lower() in (".json", ".toml"):
        if not Path(rock).is_file():
            raise ValueError(f"rock: no rock file {rock}")
        return Rock.load(rock)
    meant = f" (did you mean {rock.lower()!r}? the names are lower case)" if isinstance(rock, str) and rock.lower() in ROCKS else ""
    raise ValueError(f"rock: one of {', '.join(sorted(ROCKS))}, a rock file (.json or .toml, as smsdem calibrate "
                     f"writes) or a smsdem.Rock, got {rock!r}{meant}")
