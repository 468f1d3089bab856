//! Per-particle sums of pair loads in a fixed order.
//!
//! The pair pass writes one `PairLoad` per pair; each particle then adds the loads of its pairs in
//! ascending pair order, read through a compressed adjacency (CSR), and its wall loads. No atomics,
//! no scatter races: the sums are bit-identical for any thread count.

use crate::csr::pair_ends;
use crate::kinematics::PairLoad;

/// For each particle, the pairs it belongs to, as `pair << 1 | side` (side 1 when it is j).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct Adjacency {
    start: Vec<u32>,
    entries: Vec<u32>,
}

impl Adjacency {
    /// Adjacency of `n` particles over pairs given by `ends(k) = (i, j)`, by counting sort.
    pub fn build(n: usize, pairs: usize, ends: impl Fn(usize) -> (u32, u32)) -> Self {
        let (start, entries) = pair_ends(n, pairs, ends, |k, side| (k as u32) << 1 | side);
        Adjacency { start, entries }
    }

    /// Pair indices and sides of particle `p`.
    #[inline]
    pub fn of(&self, p: usize) -> &[u32] {
        &self.entries[self.start[p] as usize..self.start[p + 1] as usize]
    }

    /// Sum of the loads on particle `p`: force (N/m) and moment (N m/m).
    #[inline]
    pub fn sum(&self, p: usize, loads: &[PairLoad]) -> ([f64; 2], f64) {
        let (mut f, mut t) = ([0.0, 0.0], 0.0);
        for &e in self.of(p) {
            let l = &loads[(e >> 1) as usize];
            // The j end takes +force_j, the i end -force_j: as a sign rather than a branch, which the
            // mixed order of a particle's ends would mispredict; f + (-1 x) is f - x to the bit.
            let (j_end, sign) = (e & 1 == 1, (e & 1) as f64 * 2.0 - 1.0);
            f[0] += sign * l.force_j[0];
            f[1] += sign * l.force_j[1];
            t += if j_end { l.torque_j } else { l.torque_i };
        }
        (f, t)
    }
}

/// A load on one particle from outside the pair list (a wall contact).
#[derive(Debug, Clone, Copy, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ParticleLoad {
    pub particle: u32,
    /// Force, N/m.
    pub force: [f64; 2],
    /// Moment about the particle's centre, N m/m.
    pub torque: f64,
}

/// Everything that loads the particles in one step: the pair loads through the adjacency, the
/// extra loads sorted by particle, and a force field on every particle (empty for none).
#[derive(Debug, Clone, Copy)]
pub struct Loads<'a> {
    pub adjacency: &'a Adjacency,
    pub pairs: &'a [PairLoad],
    pub extra: &'a [ParticleLoad],
    /// Force on each particle, N/m (the pore-pressure coupling force).
    pub field: &'a [[f64; 2]],
}

impl Loads<'_> {
    /// Position in `extra` of the first load on a particle with index >= `p`.
    pub fn extra_from(&self, p: usize) -> usize {
        self.extra.partition_point(|l| (l.particle as usize) < p)
    }

    /// Total force (N/m) and moment (N m/m) on particle `p`: its pair loads in ascending pair order,
    /// then the field, then its extra loads from `*cursor` on (which moves past them). Call for
    /// ascending `p`.
    #[inline]
    pub fn sum(&self, p: usize, cursor: &mut usize) -> ([f64; 2], f64) {
        let (mut f, mut t) = self.adjacency.sum(p, self.pairs);
        if let Some(g) = self.field.get(p) {
            f[0] += g[0];
            f[1] += g[1];
        }
        while let Some(l) = self.extra.get(*cursor).filter(|l| l.particle as usize == p) {
            f[0] += l.force[0];
            f[1] += l.force[1];
            t += l.torque;
            *cursor += 1;
        }
        (f, t)
    }
}

/// Particles per parallel work item.
const CHUNK: usize = 1024;

/// Sets each particle's force (N/m) and moment (N m/m) to the sum of its loads.
pub fn sum_loads(force: &mut [[f64; 2]], torque: &mut [f64], loads: Loads<'_>) {
    use rayon::prelude::*;
    force.par_chunks_mut(CHUNK).zip(torque.par_chunks_mut(CHUNK)).enumerate().for_each(|(c, (f, t))| {
        let mut cursor = loads.extra_from(c * CHUNK);
        for k in 0..f.len() {
            (f[k], t[k]) = loads.sum(c * CHUNK + k, &mut cursor);
        }
    });
}
