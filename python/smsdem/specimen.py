"""Specimen geometry helpers."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as check
from .materials import Rock, rock_named
from .mixed_bonds import within_gap
from .progress import StatusLine


def hexagonal_lattice(cols: int, rows: int, radius: float) -> np.ndarray:
    """Centres of a hexagonal lattice of touching disks of one `radius` (m): `cols` per row, odd rows
    shifted by one radius, rows sqrt(3) radii apart, the first disk at the origin. (n, 2) m."""
    r = check.positive("radius", radius, "m")
    if cols < 1 or rows < 1:
        raise ValueError(f"cols, rows: need at least one of each, got {cols} x {rows}")
    col, row = np.meshgrid(np.arange(cols), np.arange(rows))
    x = 2.0 * r * col + r * (row % 2)
    y = np.sqrt(3.0) * r * row
    return np.column_stack([x.ravel(), y.ravel()])


def _overlap_strain(x: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Overlap over the sum of radii of every touching pair, dimensionless."""
    from . import _core

    p = _core.pairs_within(x, r, 0.0)
    d = np.linalg.norm(x[p[:, 0]] - x[p[:, 1]], axis=1)
    return 1.0 - d / (r[p[:, 0]] + r[p[:, 1]])


def _inside(outline: np.ndarray, x: np.ndarray, margin: float) -> np.ndarray:
    """Which points of `x` lie inside the convex polygon `outline` (counter-clockwise) at least
    `margin` (m) from every side."""
    ok = np.ones(len(x), bool)
    for a, b in zip(outline, np.roll(outline, -1, axis=0)):
        edge = b - a
        inward = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        ok &= (x - a) @ inward >= margin
    return ok


def _polygon_area(outline: np.ndarray) -> float:
    x, y = outline[:, 0], outline[:, 1]
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


#: Fewest largest radii a shape must measure across (four diameters) for `pack_polygon` to fill it.
MIN_SPAN_RADII = 8

#: Most disks `pack_polygon` packs (about 10 GiB of simulation state): a larger shape is refused.
MAX_PACKED = 10_000_000


def pack_polygon(
    outline,
    r_min: float,
    r_max: float,
    *,
    porosity: float = 0.16,
    seed: int = 0,
    stages: int = 8,
    steps_per_stage: int = 2000,
    max_overlap: float = 1e-4,
    threads: int | None = None,
    progress: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """A dense random packing of disks inside the convex polygon `outline` ((k, 2) m,
    counter-clockwise), by radius expansion (PFC's material genesis).

    Radii are drawn uniform in [r_min, r_max] (m), as many as fill the polygon to the 2D `porosity`
    (dimensionless); the disks are placed at random with shrunken radii, then grown in `stages`
    steps back to full size inside the frictionless polygon, relaxing `steps_per_stage` steps with
    local damping after each. Where that over-fills it, all radii then shrink by a common factor
    until the mean overlap of touching pairs is below `max_overlap` (a fraction of the sum of their
    radii), so that little stress is locked in; the porosity rises by about twice that shrinkage.
    Returns (positions (n, 2) m, radii (n,) m). Seeded and reproducible. `progress` shows which
    stage it is in (a minute's packing at the paper's block).
    """
    outline = check.points("outline", outline)
    lo, hi = check.positive("r_min", r_min, "m"), check.positive("r_max", r_max, "m")
    if hi < lo:
        raise ValueError(f"r_max: must be >= r_min ({lo} m), got {hi} m")
    span = outline.max(axis=0) - outline.min(axis=0)
    if span.min() < MIN_SPAN_RADII * hi:
        raise ValueError(f"outline: a {span[0]:.4g} x {span[1]:.4g} m shape is too small for disks of radius up to {hi} m "
                         f"(it needs at least 4 diameters across)")
    phi = 1.0 - check.in_range("porosity", porosity, 0.1, 0.9, "-", hi_open=False)
    stages = check.whole("stages", stages)
    steps_per_stage = check.whole("steps_per_stage", steps_per_stage)
    seed = check.whole("seed", seed, minimum=0)
    max_overlap = check.positive("max_overlap", max_overlap, "-")
    line = StatusLine() if check.flag("progress", progress) else None
    mean_area = np.pi * (hi**3 - lo**3) / (3 * (hi - lo)) if hi > lo else np.pi * lo**2
    n = int(round(phi * _polygon_area(outline) / mean_area))
    if n > MAX_PACKED:
        raise ValueError(f"outline: a {span[0]:.4g} x {span[1]:.4g} m shape holds about {n:.3g} disks of radius "
                         f"{lo}-{hi} m; at most {MAX_PACKED:.0e} are packed (is a length in mm given as m?)")
    rng = np.random.default_rng(seed)
    radii = rng.uniform(lo, hi, n)
    x = np.empty((0, 2))
    while len(x) < n:
        trial = rng.uniform(outline.min(axis=0), outline.max(axis=0), size=(2 * n, 2))
        x = np.vstack([x, trial[_inside(outline, trial, hi)]])
    x = x[:n]
    # One stage grows the disks to full size at once (linspace's one point would be its start).
    for k, scale in enumerate(np.linspace(0.4, 1.0, stages) if stages > 1 else [1.0]):
        if line is not None:
            line.show(f"packing {n:,} disks: growing them, stage {k + 1} of {stages}")
        x = _relax(x, radii * scale, outline, steps_per_stage, threads)
    if line is not None:
        line.show(f"packing {n:,} disks: relieving their overlaps   ")
    packed = _relieve_overlap(x, radii, outline, max_overlap, steps_per_stage, threads)
    if line is not None:
        line.end()
    return packed


def _relax(x: np.ndarray, r: np.ndarray, outline: np.ndarray, steps: int, threads: int | None) -> np.ndarray:
    """Positions after `steps` steps of frictionless, heavily damped settling inside `outline`."""
    from .materials import LinearContact
    from .simulation import Simulation

    sim = Simulation.from_particles(x, r, density=2650.0, contact=LinearContact(modulus=1e8, friction=0.0), damping=0.7, threads=threads)
    sim.add_wall(outline)
    sim.step(steps)
    return np.array(sim.positions)


def _relieve_overlap(x, r, outline, max_overlap, steps, threads):
    """Shrink all radii by a common factor, and settle, until the mean overlap of touching pairs is
    below `max_overlap` (a fraction of the sum of their radii): little stress stays locked in."""
    for _ in range(10):
        overlap = _overlap_strain(x, r)
        if len(overlap) == 0 or overlap.mean() < max_overlap:
            break
        r = r * (1.0 - overlap.mean())
        x = _relax(x, r, outline, steps, threads)
    return x, r


def contact_counts(x, r, outline, gap: float) -> np.ndarray:
    """Contacts of each particle within a surface gap `gap` (m): its neighbours, and each side of the
    container `outline` it touches, as PFC counts them to find floaters. (n,) int."""
    pairs = within_gap(x, r, gap)
    counts = np.bincount(pairs.ravel(), minlength=len(x))
    for a, b in zip(outline, np.roll(outline, -1, axis=0)):
        edge = b - a
        inward = np.array([-edge[1], edge[0]]) / np.linalg.norm(edge)
        counts += (x - a) @ inward - r < gap
    return counts


def eliminate_floaters(x, r, outline, gap: float, r_max: float, *, max_overlap: float = 1e-4, rounds: int = 8,
                       steps: int = 1000, threads: int | None = None):
    """PFC's floater elimination: a particle with fewer than 3 contacts within `gap` (m)
    (`contact_counts`) rattles in a cage and would hold no bonds. Each round grows every floater
    towards its third-nearest neighbour (by at most 10 % and never beyond `r_max`, m), lets the
    packing settle for `steps` steps and relieves the overlap it made (`_relieve_overlap`).
    Particles still floating after `rounds` rounds are removed. Returns (positions, radii)."""
    from . import _core

    gap, r_max = check.non_negative("gap", gap, "m"), check.positive("r_max", r_max, "m")
    max_overlap = check.positive("max_overlap", max_overlap, "-")
    x, r = np.array(x, dtype=float), np.array(r, dtype=float)
    for _ in range(rounds):
        floaters = np.flatnonzero(contact_counts(x, r, outline, gap) < 3)
        if len(floaters) == 0:
            return x, r
        pairs = _core.pairs_within(x, r, r_max)
        gaps = np.linalg.norm(x[pairs[:, 0]] - x[pairs[:, 1]], axis=1) - r[pairs].sum(axis=1)
        for i in floaters:
            ordered = np.sort(gaps[(pairs[:, 0] == i) | (pairs[:, 1] == i)])
            if len(ordered) >= 3:
                r[i] = min(r[i] + min(ordered[2] - 0.5 * gap, 0.1 * r[i]), r_max)
        x = _relax(x, r, outline, steps, threads)
        x, r = _relieve_overlap(x, r, outline, max_overlap, steps, threads)
    while (held := contact_counts(x, r, outline, gap) >= 3).sum() < len(x):
        x, r = x[held], r[held]
    if len(x) == 0:
        raise ValueError("packing: no particle has 3 contacts within the bond gap after floater elimination; the "
                         "packing did not settle (give more stages or steps_per_stage)")
    return x, r


def _spread_bits(v: np.ndarray) -> np.ndarray:
    """The low 16 bits of each of `v` moved to the even bit positions (for a Morton code)."""
    v = v & 0xFFFF
    v = (v | (v << 8)) & 0x00FF00FF
    v = (v | (v << 4)) & 0x0F0F0F0F
    v = (v | (v << 2)) & 0x33333333
    return (v | (v << 1)) & 0x55555555


def spatial_order(x: np.ndarray, cell: float) -> np.ndarray:
    """A permutation that lists the points `x` ((n, 2) m) along a Z-order (Morton) curve over cells
    of `cell` m, so that particles near in space are near in memory. The engine's pair and kernel
    loops then find their neighbours in cache: on the paper's block this made the coupled step 1.6
    times faster than a random order (benchmarks/RESULTS.md)."""
    c = np.floor((x - x.min(axis=0)) / check.positive("cell", cell, "m")).astype(np.int64)
    return np.argsort(_spread_bits(c[:, 0]) | (_spread_bits(c[:, 1]) << 1), kind="stable")


def _fits(name: str, length, rock: Rock) -> float:
    """A specimen dimension (m), refused under the four largest diameters `pack_polygon` needs."""
    least = MIN_SPAN_RADII * rock.r_max
    length = check.positive(name, length, "m")
    if length < least:
        raise ValueError(f"{name}: {length:g} m is under four diameters of the rock's largest disks "
                         f"(radius {rock.r_max:g} m); at least {least:g} m")
    return length


def rectangle_outline(width: float, height: float) -> np.ndarray:
    """Corners of a `width` x `height` rectangle (m) with its lower-left corner at the origin."""
    w, h = check.positive("width", width, "m"), check.positive("height", height, "m")
    return np.array([[0.0, 0.0], [w, 0.0], [w, h], [0.0, h]])


def disk_outline(diameter: float, sides: int = 64) -> np.ndarray:
    """A regular polygon of `sides` sides inscribed in a circle of `diameter` (m) centred at the origin."""
    r = 0.5 * check.positive("diameter", diameter, "m")
    a = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
    return r * np.column_stack([np.cos(a), np.sin(a)])


def pack_rectangle(width: float, height: float, r_min: float, r_max: float, **kw) -> tuple[np.ndarray, np.ndarray]:
    """`pack_polygon` in a `width` x `height` rectangle (m) with its lower-left corner at the origin."""
    return pack_polygon(rectangle_outline(width, height), r_min, r_max, **kw)


def _check_packing_keywords(packing: dict) -> None:
    """Refuses a keyword `pack_polygon` does not take, naming those it does: a misspelt `seed=`
    would otherwise be told as pack_polygon's, a function the caller never called."""
    import inspect

    taken = [k for k, p in inspect.signature(pack_polygon).parameters.items()
             if p.kind is p.KEYWORD_ONLY and k != "seed"]
    unknown = [k for k in packing if k not in taken]
    if unknown:
        raise TypeError(f"unexpected keyword argument{'s' if len(unknown) > 1 else ''} {', '.join(map(repr, unknown))}: "
                        f"a specimen takes seed and the packing's {', '.join(taken)}")


#: PFC local damping of the quasi-static lab tests (physics.md section 1): high, so the specimen
#: follows the platens without ringing; the cut's is smsdem.cutting.CUTTING_DAMPING.
LAB_DAMPING = 0.7


@dataclass(frozen=True, eq=False)  # arrays: `==` is identity
class Specimen:
    """A bonded specimen of a rock: its particles, soft flags and bonds, ready to simulate.

    Attributes: positions (n, 2) m, radii (n,) m, soft (n,) bool, bond_pairs (m, 2), outline (k, 2) m
    (the container it was packed in), porosity (2D, dimensionless), locked_in_stress (mean normal
    stress held by the contacts as packed, with the rock's contact stiffness, Pa), seed (the
    packing's; None where it was built from arrays).
    """

    rock: Rock
    positions: np.ndarray
    radii: np.ndarray
    soft: np.ndarray
    bond_pairs: np.ndarray
    outline: np.ndarray
    porosity: float
    locked_in_stress: float
    seed: int | None = None

    @classmethod
    def rectangle(cls, width: float, height: float, rock: Rock | str, seed: int = 0, **packing) -> "Specimen":
        """A `width` x `height` rectangle (m), lower-left corner at the origin, of `rock` (a Rock,
        a name in smsdem.materials.ROCKS or a rock file: materials.rock_named), packed with `seed` (a whole number: the same seed, the
        same specimen; the lab tests' default too, where smsdem.Case and `smsdem cut` take 1).
        `packing` goes to `pack_polygon` (porosity=, stages=, progress=, ...)."""
        rock = rock_named(rock)
        width, height = _fits("width", width, rock), _fits("height", height, rock)
        return cls.pack(rectangle_outline(width, height), rock, seed, **packing)

    @classmethod
    def disk(cls, diameter: float, rock: Rock | str, seed: int = 0, **packing) -> "Specimen":
        """A disk of `diameter` (m) centred at the origin (a 64-sided polygon) of `rock`, packed
        with `seed` (as `rectangle`)."""
        rock = rock_named(rock)
        return cls.pack(disk_outline(_fits("diameter", diameter, rock)), rock, seed, **packing)

    @classmethod
    def pack(cls, outline, rock: Rock | str, seed: int = 0, **packing) -> "Specimen":
        """Pack the convex polygon `outline` (m) with `seed` (as `rectangle`), eliminate floaters (`eliminate_floaters`), mark
        the soft particles, list the particles in `spatial_order` and bond every pair closer than
        the rock's bond gap."""
        from . import _core

        rock = rock_named(rock)
        outline = check.points("outline", outline)
        _check_packing_keywords(packing)
        x, r = pack_polygon(outline, rock.r_min, rock.r_max, seed=seed, **packing)
        x, r = eliminate_floaters(x, r, outline, rock.bond_gap, rock.r_max, threads=packing.get("threads"))
        soft = np.random.default_rng([seed, 1]).random(len(x)) < rock.soft_fraction
        # Soft flags are drawn first, so each particle keeps its flag whatever the order.
        order = spatial_order(x, 4.0 * rock.r_max)
        x, r, soft = x[order], r[order], soft[order]
        area = _polygon_area(outline)
        return cls(
            rock=rock,
            positions=x,
            radii=r,
            soft=soft,
            bond_pairs=within_gap(x, r, rock.bond_gap),
            outline=outline,
            porosity=1.0 - float(np.pi * (r**2).sum() / area),
            locked_in_stress=_core.locked_in_stress(x, r, rock.contact.modulus, area),  # the contact law's own
            seed=int(seed),
        )

    def __len__(self) -> int:
        return len(self.positions)

    def __repr__(self) -> str:
        # The dataclass's own repr prints every array: thousands of numbers.
        size = np.ptp(self.outline, axis=0)
        return (f"Specimen(rock={self.rock.name!r}, {len(self)} particles, {len(self.bond_pairs)} bonds, "
                f"outline {size[0]:g} x {size[1]:g} m, porosity {self.porosity:.3f})")

    def simulation(self, *, fixed=None, damping: float = LAB_DAMPING, **kw):
        """A Simulation of this specimen with the rock's laws and mixed bonds. `damping` is PFC's
        local damping, dimensionless (LAB_DAMPING by default, the lab tests'); `kw` goes to
        Simulation.from_particles."""
        from .simulation import Simulation

        rock = self.rock
        return Simulation.from_particles(
            self.positions, self.radii, density=rock.density, contact=rock.contact, bond=rock.bond,
            bond_pairs=self.bond_pairs, soft=self.soft, soft_factor=rock.soft_factor, soft_rule=rock.soft_rule, fixed=fixed,
            damping=damping, **kw,
        )
