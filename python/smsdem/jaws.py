"""The ISRM's curved loading jaws of the Brazilian test (ISRM 1978): arcs of 1.5 times the disk's
radius, as rigid polygons placed to just touch a packed disk at its poles."""

from __future__ import annotations

import numpy as np

#: The ISRM (1978) jaws: radius 1.5 times the disk's; the arc of each spans this half-angle of its
#: own circle (deg), far wider than the ~10 deg of disk it touches before the split, in this many
#: straight segments (each about 2 mm on the paper's disk, longer than a particle, so that few
#: particles sit at a concave vertex, where one meets both segments; odd, so that a segment's
#: middle, not a vertex, meets the disk's pole).
JAW_HALF_ANGLE_DEG = 25.0
JAW_SEGMENTS = 9


def jaw_outline(centre_x: float, face_y: float, disk_radius: float, jaw_ratio: float, facing: int) -> np.ndarray:
    """A curved loading jaw as a closed polygon (m): segments tangent to a circle of radius
    `jaw_ratio` * `disk_radius` (so that no chord cuts inside it) touching the disk at
    (`centre_x`, `face_y`), concave towards the disk, which lies above it for `facing` = +1 (the
    lower jaw) and below it for -1; closed behind by a back 0.2 disk radii deep."""
    a = np.radians(np.linspace(-JAW_HALF_ANGLE_DEG, JAW_HALF_ANGLE_DEG, JAW_SEGMENTS + 1))
    radius = jaw_ratio * disk_radius
    corner = radius / np.cos(0.5 * (a[1] - a[0]))  # the vertices of the tangent polygon
    centre_y = face_y + facing * radius
    arc = np.c_[centre_x + corner * np.sin(a), centre_y - facing * corner * np.cos(a)]
    back = face_y - facing * 0.2 * disk_radius
    return np.vstack([arc, [[arc[-1, 0], back], [arc[0, 0], back]]])


def _clearance(x: np.ndarray, r: np.ndarray, outline: np.ndarray) -> float:
    """Smallest gap between the disks (centres `x`, radii `r`, m) and the closed polygon `outline`, m."""
    a, b = outline, np.roll(outline, -1, axis=0)
    ab = b - a
    t = np.clip(np.einsum("pkd,kd->pk", x[:, None, :] - a, ab) / (ab * ab).sum(axis=1), 0.0, 1.0)
    nearest = a + t[..., None] * ab
    return float((np.linalg.norm(x[:, None, :] - nearest, axis=2).min(axis=1) - r).min())


def jaw_face(x: np.ndarray, r: np.ndarray, centre_x: float, face_y: float, disk_radius: float, jaw_ratio: float,
             facing: int) -> float:
    """Where the jaw of `jaw_outline` touching the disk's pole at `face_y` must touch instead (m) to
    clear every particle (centres `x`, radii `r`, m) with one just touching: a packed disk is not
    quite round, so a particle beside the pole may reach past the jaw's face. The disk's centre is
    at `centre_x` and its radius `disk_radius` (m); `jaw_ratio` and `facing` as `jaw_outline`'s."""
    for _ in range(4):  # a particle off the axis moves away from a sloping segment a little less than the jaw
        face_y += facing * _clearance(x, r, jaw_outline(centre_x, face_y, disk_radius, jaw_ratio, facing))
    return face_y


def box_centre(x: np.ndarray, r: np.ndarray) -> np.ndarray:
    """Centre of the box around the disks (centres `x`, radii `r`, m), m."""
    return 0.5 * ((x - r[:, None]).min(axis=0) + (x + r[:, None]).max(axis=0))


def add_jaws(sim, x: np.ndarray, r: np.ndarray, speed: float, jaw_ratio: float):
    """Two frictionless curved jaws just touching the disk's bottom and top, closing at `speed`
    (m/s, both together). Returns (bottom, top, initial gap between their faces in m)."""
    bottom_y, top_y = (x[:, 1] - r).min(), (x[:, 1] + r).max()
    centre_x = box_centre(x, r)[0]
    radius = 0.5 * (top_y - bottom_y)
    faces = [jaw_face(x, r, centre_x, y, radius, jaw_ratio, facing) for y, facing in ((bottom_y, +1), (top_y, -1))]
    bottom, top = (sim.add_wall(jaw_outline(centre_x, y, radius, jaw_ratio, facing), velocity=(0.0, 0.5 * facing * speed),
                                friction=0.0) for y, facing in zip(faces, (+1, -1)))
    return bottom, top, faces[1] - faces[0]
