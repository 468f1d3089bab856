"""Tool geometry: the cutter as a rigid polygon (physics.md section 4)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _validate as check

#: The thinnest wedge taken, degrees: no cutter is thinner, and a tip angle under it is most often
#: one given in radians (1.047 for the paper's 60 degrees).
MIN_TIP_ANGLE = 5.0

#: The fastest cut taken, m/s: a mining drum's picks move at a few m/s and the paper's at 1 m/s;
#: 1000 is most often 1000 mm/s given as m/s.
MAX_CUTTING_SPEED = 100.0

#: The slowest cut taken, m/s: at 0.1 mm/s a 10 mm cut is 100 s of the rock's time, some 1e9 steps.
MIN_CUTTING_SPEED = 1e-4


def wedge_polygon(tip, length: float, rake_angle: float = 15.0, tip_angle: float = 60.0) -> np.ndarray:
    """Vertices (3, 2) m of a wedge cutter moving in +x with its tip at `tip` (m).

    The rake face, which meets the rock, leans back `rake_angle` degrees from the vertical (the
    surface normal); the clearance face follows `tip_angle` degrees further round. The paper's wedge
    (tip angle 60, axis at 45 degrees to the surface) has a 15-degree rake. Both faces are `length` m
    long.
    """
    tip = check.points("tip", [tip], 1)[0]
    length = check.positive("length", length, "m")
    rake = np.radians(90.0 + check.in_range("rake_angle", rake_angle, -90.0, 90.0, "degrees"))
    clearance = rake + np.radians(check.in_range("tip_angle", tip_angle, 0.0, 180.0, "degrees"))
    return np.array([
        tip,
        tip + length * np.array([np.cos(rake), np.sin(rake)]),
        tip + length * np.array([np.cos(clearance), np.sin(clearance)]),
    ])


@dataclass(frozen=True)
class Cutter:
    """A rigid wedge cutter moving at constant speed in +x (physics.md section 4; the paper's Fig. 6).

    Parameters
    ----------
    tip_angle : float
        Angle between the rake and clearance faces, degrees, in [5, 180).
    inclination : float
        Angle of the wedge's axis to the rock surface, degrees, in [tip_angle/2, 90). The rake face
        leans back 90 - inclination - tip_angle/2 degrees from the surface normal (15 for the paper's
        60 and 45); the clearance face rises inclination - tip_angle/2 above the cut floor (15).
    depth : float
        Cutting depth below the rock surface, m.
    speed : float
        Cutting speed, m/s, from 1e-4 to 100 (the paper's 1).
    friction : float
        Coulomb friction coefficient between the cutter and the particles, dimensionless.
    face_length : float, optional
        Length of both faces, m; default three cutting depths, so the chips ride on the rake face.
    """

    tip_angle: float = 60.0
    inclination: float = 45.0
    depth: float = 0.015
    speed: float = 1.0
    friction: float = 0.5
    face_length: float | None = None

    def __post_init__(self):
        set_ = object.__setattr__
        set_(self, "tip_angle", check.in_range("cutter.tip_angle", self.tip_angle, 0.0, 180.0, "degrees", lo_open=True))
        set_(self, "inclination", check.in_range("cutter.inclination", self.inclination, 0.0, 90.0, "degrees"))
        set_(self, "depth", check.small_length("cutter.depth", self.depth, "cutting depth"))
        set_(self, "speed", check.positive("cutter.speed", self.speed, "m/s"))
        set_(self, "friction", check.non_negative("cutter.friction", self.friction, "-"))
        length = 3.0 * self.depth if self.face_length is None else self.face_length
        set_(self, "face_length", check.positive("cutter.face_length", length, "m"))
        if self.speed > MAX_CUTTING_SPEED:
            raise ValueError(f"cutter.speed: {self.speed:g} m/s is faster than any cutter (at most {MAX_CUTTING_SPEED:g} "
                             f"m/s; the paper's is 1); smsdem takes SI units ({self.speed:g} mm/s is "
                             f"{self.speed * 1e-3:g} m/s)")
        if self.speed < MIN_CUTTING_SPEED:
            raise ValueError(f"cutter.speed: {self.speed:g} m/s is slower than smsdem cuts (at least {MIN_CUTTING_SPEED:g} "
                             f"m/s: a 10 mm cut at it is 100 s of the rock's time, some 1e9 time steps; the paper's "
                             f"is 1 m/s)")
        if self.tip_angle < MIN_TIP_ANGLE:
            raise ValueError(f"cutter.tip_angle: {self.tip_angle:g} degrees is thinner than any cutter (at least "
                             f"{MIN_TIP_ANGLE:g}); angles are in degrees, not radians (the paper's wedge: 60)")
        if self.clearance_angle < 0.0:
            raise ValueError(f"cutter.inclination, cutter.tip_angle: the clearance face would dip {-self.clearance_angle:.1f} "
                             f"degrees below the cut floor, so the wedge's heel would cut deeper than its tip; the "
                             f"inclination must be at least half the tip angle ({0.5 * self.tip_angle:g} degrees)")

    @classmethod
    def wedge(cls, tip_angle: float = 60.0, inclination: float = 45.0, depth: float = 0.015, speed: float = 1.0,
              friction: float = 0.5) -> "Cutter":
        """The paper's wedge: `tip_angle` and `inclination` in degrees, `depth` in m, `speed` in m/s,
        `friction` the Coulomb coefficient between the cutter and the particles (dimensionless)."""
        return cls(tip_angle=tip_angle, inclination=inclination, depth=depth, speed=speed, friction=friction)

    @property
    def rake_angle(self) -> float:
        """Angle of the rake face from the surface normal, degrees (positive leans back)."""
        return 90.0 - self.inclination - 0.5 * self.tip_angle

    @property
    def clearance_angle(self) -> float:
        """Angle of the clearance face above the cut floor, degrees (15 for the paper's wedge)."""
        return self.inclination - 0.5 * self.tip_angle

    def polygon(self, tip) -> np.ndarray:
        """Vertices (3, 2) m of the cutter with its tip at `tip` (m)."""
        return wedge_polygon(tip, self.face_length, rake_angle=self.rake_angle, tip_angle=self.tip_angle)
