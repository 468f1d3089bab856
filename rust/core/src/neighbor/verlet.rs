//! The Verlet list: particle pairs and particle-wall segments closer than a skin, rebuilt only when
//! something moved far enough to bring a new pair into contact.
//!
//! Two disks that each moved d since the build close their gap by at most 2 d; a disk and a wall by
//! d + d_wall. The list stays valid while 2 d_max < skin and d_max + d_wall,max < skin.

use rayon::prelude::*;

use crate::contact::linear::{pair_stiffness, spring_energy, LinearContact};
use crate::forces::NO_BOND;
use crate::neighbor::grid::pairs_within;
use crate::state::{Bond, Contact, Particles};
use crate::wall::{closest_feature, Wall, WallCandidate};

const CHUNK: usize = 512;

#[derive(Debug, Clone, serde::Serialize, serde::Deserialize)]
pub struct Verlet {
    /// Extra range of the lists beyond touching, m.
    pub skin: f64,
    /// Positions at the last build, m.
    pub reference: Vec<[f64; 2]>,
    /// Largest squared particle displacement since the build, m^2 (set by the motion stage).
    pub max_drift2: f64,
    wall_reference: Vec<[f64; 2]>,
    stale: bool,
}

impl Verlet {
    /// A list that must be built before first use.
    pub fn new(skin: f64, n: usize) -> Self {
        Verlet { skin, reference: vec![[0.0; 2]; n], max_drift2: 0.0, wall_reference: Vec::new(), stale: true }
    }

    /// Forces a rebuild at the next step (a wall was added, say).
    pub fn invalidate(&mut self) {
        self.stale = true;
    }

    pub fn needs_rebuild(&self, walls: &[Wall]) -> bool {
        let drift = self.max_drift2.sqrt();
        let wall_drift = walls
            .iter()
            .zip(&self.wall_reference)
            .map(|(w, r)| ((w.displacement[0] - r[0]).powi(2) + (w.displacement[1] - r[1]).powi(2)).sqrt())
            .fold(0.0, f64::max);
        self.stale || walls.len() != self.wall_reference.len() || 2.0 * drift >= self.skin || drift + wall_drift >= self.skin
    }

    /// Rebuilds the pair list (pairs within the skin, and every intact bond's pair however far),
    /// carrying each surviving pair's forces, and the wall candidates. `bonds` are sorted by (i, j).
    /// Returns the energy, J/m, of the shear springs of pairs that left the list: they parted since
    /// the last step, by more than the skin, and give it up as an opening contact does under `law`
    /// (`linear_contact`); unbooked, a small skin would lose it from the ledger.
    pub fn rebuild(
        &mut self,
        p: &Particles,
        walls: &[Wall],
        bonds: &[Bond],
        contacts: &mut Vec<Contact>,
        candidates: &mut Vec<WallCandidate>,
        law: &LinearContact,
    ) -> f64 {
        let old = std::mem::take(contacts);
        let bonded: Vec<[u32; 2]> = bonds.iter().filter(|b| b.intact).map(|b| [b.i, b.j]).collect();
        *contacts = sorted_union(pairs_within(&p.position, &p.radius, self.skin), bonded)
            .par_iter()
            .map(|&[i, j]| {
                let bond = match bonds.binary_search_by_key(&(i, j), |b| (b.i, b.j)) {
                    Ok(k) if bonds[k].intact => k as u32,
                    _ => NO_BOND,
                };
                match old.binary_search_by_key(&(i, j), |c| (c.i, c.j)) {
                    Ok(k) => Contact { bond, ..old[k] },
                    Err(_) => Contact { i, j, bond, normal: 0.0, shear: 0.0 },
                }
            })
            .collect();
        let listed = &*contacts;
        let released = (old.iter().filter(|c| c.shear != 0.0))
            .filter(|c| listed.binary_search_by_key(&(c.i, c.j), |n| (n.i, n.j)).is_err())
            .map(|c| spring_energy(c.shear, pair_stiffness(law, p.radius[c.i as usize], p.radius[c.j as usize]).1))
            .sum();
        *candidates = wall_candidates(p, walls, self.skin);
        self.reference.clone_from(&p.position);
        self.wall_reference = walls.iter().map(|w| w.displacement).collect();
        self.max_drift2 = 0.0;
        self.stale = false;
        released
    }
}

/// The union of two sorted lists of pairs, sorted, each pair once.
fn sorted_union(a: Vec<[u32; 2]>, b: Vec<[u32; 2]>) -> Vec<[u32; 2]> {
    let mut out = Vec::with_capacity(a.len().max(b.len()));
    let (mut x, mut y) = (a.into_iter().peekable(), b.into_iter().peekable());
    loop {
        let next = match (x.peek(), y.peek()) {
            (Some(p), Some(q)) if p < q => x.next(),
            (Some(p), Some(q)) if p > q => y.next(),
            (Some(_), Some(_)) => {
                y.next();
                x.next()
            }
            (Some(_), None) => x.next(),
            (None, Some(_)) => y.next(),
            (None, None) => return out,
        };
        out.extend(next);
    }
}

/// Every (particle, wall, segment) with a surface gap below `skin` (m), sorted.
pub fn wall_candidates(p: &Particles, walls: &[Wall], skin: f64) -> Vec<WallCandidate> {
    if walls.is_empty() {
        return Vec::new();
    }
    let boxes: Vec<([f64; 2], [f64; 2])> = walls.iter().map(|w| crate::neighbor::grid::bounding_box(&w.vertices)).collect();
    let chunks: Vec<Vec<WallCandidate>> = (0..p.len())
        .into_par_iter()
        .step_by(CHUNK)
        .map(|start| {
            let mut out = Vec::new();
            for q in start..(start + CHUNK).min(p.len()) {
                let (x, reach) = (p.position[q], p.radius[q] + skin);
                for (w, (wall, (lo, hi))) in walls.iter().zip(&boxes).enumerate() {
                    if x[0] < lo[0] - reach || x[0] > hi[0] + reach || x[1] < lo[1] - reach || x[1] > hi[1] + reach {
                        continue;
                    }
                    for s in 0..wall.segment_count() {
                        if closest_feature(wall, s, x).1 < reach {
                            out.push(WallCandidate { particle: q as u32, wall: w as u32, segment: s as u32 });
                        }
                    }
                }
            }
            out
        })
        .collect();
    chunks.concat()
}

#[cfg(test)]
mod tests {
    use super::sorted_union;

    #[test]
    fn union_of_sorted_pair_lists() {
        let a = vec![[0, 1], [0, 3], [2, 5]];
        let b = vec![[0, 2], [0, 3], [4, 9]];
        assert_eq!(sorted_union(a, b.clone()), vec![[0, 1], [0, 2], [0, 3], [2, 5], [4, 9]]);
        assert_eq!(sorted_union(Vec::new(), b.clone()), b);
    }
}
