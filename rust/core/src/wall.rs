//! Rigid polygon walls moving with a prescribed velocity: the cutter and the platens
//! (physics.md section 1, "Walls").
//!
//! A wall of two vertices is one segment; of three or more, a closed polygon. A disk touching a wall
//! meets its closest feature, a segment's interior or a vertex, with a linear contact of
//! particle-wall stiffness. A vertex shared by two segments is one feature, so a disk at a corner
//! gets one contact, not two; and a vertex is met only where it is the closest point of both
//! segments, so a disk beside a convex corner whose centre projects onto one face is pushed by
//! that face alone, not by the face and the corner at once (which doubled the force and made
//! energy as the disk passed from the corner to the face).

use crate::error::Error;

#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Wall {
    /// Polygon vertices, m (they move with the wall).
    pub vertices: Vec<[f64; 2]>,
    /// Prescribed velocity, m/s.
    pub velocity: [f64; 2],
    /// Coulomb friction coefficient of particle-wall contacts.
    pub friction: f64,
    /// Force of the particles on the wall during the last step, N/m.
    pub force: [f64; 2],
    /// Displacement since creation, m.
    pub displacement: [f64; 2],
}

impl Wall {
    pub fn new(vertices: Vec<[f64; 2]>, velocity: [f64; 2], friction: f64) -> Result<Self, Error> {
        if vertices.len() < 2 {
            return Err(Error::invalid("vertices", format!("a wall needs at least 2 vertices, got {}", vertices.len())));
        }
        if vertices.iter().flatten().any(|c| !c.is_finite()) {
            return Err(Error::invalid("vertices", "every vertex coordinate must be finite (m)"));
        }
        if (0..vertices.len()).any(|k| vertices[k] == vertices[(k + 1) % vertices.len()]) {
            return Err(Error::invalid("vertices", "consecutive vertices coincide: a segment has zero length"));
        }
        check_velocity(velocity)?;
        if !(friction >= 0.0 && friction.is_finite()) {
            return Err(Error::invalid("friction", format!("must be a finite number >= 0, got {friction}")));
        }
        Ok(Wall { vertices, velocity, friction, force: [0.0; 2], displacement: [0.0; 2] })
    }

    pub fn segment_count(&self) -> usize {
        if self.vertices.len() == 2 {
            1
        } else {
            self.vertices.len()
        }
    }

    /// End points of segment `k`, and the indices of those vertices.
    pub fn segment(&self, k: usize) -> ([f64; 2], [f64; 2], usize, usize) {
        let b = (k + 1) % self.vertices.len();
        (self.vertices[k], self.vertices[b], k, b)
    }

    /// Moves the wall by its velocity over `dt` (s).
    pub fn advance(&mut self, dt: f64) {
        let d = [self.velocity[0] * dt, self.velocity[1] * dt];
        for v in &mut self.vertices {
            v[0] += d[0];
            v[1] += d[1];
        }
        self.displacement[0] += d[0];
        self.displacement[1] += d[1];
    }

    /// Smallest distance from `x` to the wall, m.
    pub fn distance(&self, x: [f64; 2]) -> f64 {
        (0..self.segment_count()).map(|k| closest_feature(self, k, x).1).fold(f64::INFINITY, f64::min)
    }
}

pub fn check_velocity(velocity: [f64; 2]) -> Result<(), Error> {
    if velocity.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(Error::invalid("velocity", "wall velocity components must be finite (m/s)"))
    }
}

/// Closest point of segment `k` of `wall` to `x`: (point, distance, feature). Features number a
/// vertex v as 2 v and the interior of segment k as 2 k + 1.
#[inline]
pub fn closest_feature(wall: &Wall, k: usize, x: [f64; 2]) -> ([f64; 2], f64, u32) {
    let (a, b, va, vb) = wall.segment(k);
    let ab = [b[0] - a[0], b[1] - a[1]];
    let t = projection(a, b, x);
    let (point, feature) = if t <= 0.0 {
        (a, 2 * va as u32)
    } else if t >= 1.0 {
        (b, 2 * vb as u32)
    } else {
        ([a[0] + t * ab[0], a[1] + t * ab[1]], 2 * k as u32 + 1)
    };
    let d = ((x[0] - point[0]).powi(2) + (x[1] - point[1]).powi(2)).sqrt();
    (point, d, feature)
}

/// Where `x` projects on the line through `a` and `b`: 0 at `a`, 1 at `b`.
#[inline]
fn projection(a: [f64; 2], b: [f64; 2], x: [f64; 2]) -> f64 {
    let ab = [b[0] - a[0], b[1] - a[1]];
    ((x[0] - a[0]) * ab[0] + (x[1] - a[1]) * ab[1]) / (ab[0] * ab[0] + ab[1] * ab[1])
}

/// Whether vertex `v` is the closest point to `x` of every segment meeting at it. Where `x`
/// projects inside one of them, that segment's face is nearer than the vertex and is the feature
/// the disk meets.
pub fn vertex_is_closest(wall: &Wall, v: usize, x: [f64; 2]) -> bool {
    let n = wall.vertices.len();
    let after = (n > 2 || v == 0).then_some(v);
    let before = (n > 2 || v == 1).then(|| (v + n - 1) % n);
    [after, before].into_iter().flatten().all(|k| {
        let (a, b, _, _) = wall.segment(k);
        let t = projection(a, b, x);
        t <= 0.0 || t >= 1.0
    })
}

/// Whether features `a` and `b` of `wall` (numbered as `closest_feature` does) meet: a segment's
/// interior and one of its end vertices. A closed polygon's last segment meets vertex 0.
pub fn features_adjacent(wall: &Wall, a: u32, b: u32) -> bool {
    let count = if wall.vertices.len() == 2 { 3 } else { 2 * wall.vertices.len() as u32 };
    let (lo, hi) = (a.min(b), a.max(b));
    hi - lo == 1 || wall.vertices.len() > 2 && lo == 0 && hi == count - 1
}

/// A particle-segment pair found by the neighbour search (within the skin).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize, serde::Deserialize)]
pub struct WallCandidate {
    pub particle: u32,
    pub wall: u32,
    pub segment: u32,
}

/// A touching particle-wall pair with its carried shear force.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WallContact {
    pub particle: u32,
    pub wall: u32,
    pub feature: u32,
    /// Normal force, N/m, compression positive.
    pub normal: f64,
    /// Shear force on the wall along s, N/m.
    pub shear: f64,
}

impl WallContact {
    pub fn key(&self) -> (u32, u32, u32) {
        (self.particle, self.wall, self.feature)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_features_of_a_triangle() {
        let w = Wall::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [0.0; 2], 0.3).unwrap();
        assert_eq!(w.segment_count(), 3);
        let (p, d, f) = closest_feature(&w, 0, [0.5, -0.2]);
        assert_eq!((p, f), ([0.5, 0.0], 1));
        assert!((d - 0.2).abs() < 1e-15);
        // Beyond the corner at vertex 1 both adjacent segments name the same feature.
        assert_eq!(closest_feature(&w, 0, [1.5, -0.5]).2, 2);
        assert_eq!(closest_feature(&w, 1, [1.5, -0.5]).2, 2);
        assert!((w.distance([2.0, 0.0]) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn adjacent_features_meet_at_a_vertex() {
        let triangle = Wall::new(vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]], [0.0; 2], 0.3).unwrap();
        // Segment 0 (feature 1) runs from vertex 0 (feature 0) to vertex 1 (feature 2); the last
        // segment (feature 5) closes the triangle at vertex 0.
        assert!(features_adjacent(&triangle, 1, 0) && features_adjacent(&triangle, 1, 2));
        assert!(features_adjacent(&triangle, 5, 0) && features_adjacent(&triangle, 0, 5));
        assert!(!features_adjacent(&triangle, 1, 3) && !features_adjacent(&triangle, 0, 2) && !features_adjacent(&triangle, 1, 1));
        let segment = Wall::new(vec![[0.0, 0.0], [1.0, 0.0]], [0.0; 2], 0.3).unwrap();
        assert!(features_adjacent(&segment, 0, 1) && features_adjacent(&segment, 1, 2) && !features_adjacent(&segment, 0, 2));
    }

    #[test]
    fn bad_walls_are_refused() {
        assert!(Wall::new(vec![[0.0, 0.0]], [0.0; 2], 0.3).is_err());
        assert!(Wall::new(vec![[0.0, 0.0], [0.0, 0.0]], [0.0; 2], 0.3).is_err());
        assert!(Wall::new(vec![[0.0, 0.0], [1.0, 0.0]], [f64::NAN, 0.0], 0.3).is_err());
        assert!(Wall::new(vec![[0.0, 0.0], [1.0, 0.0]], [0.0; 2], -1.0).is_err());
    }
}
