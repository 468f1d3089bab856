//! Per-particle sums of pair loads in a fixed order.
//!
//! Pair passes write one `PairLoad` per pair; each particle then adds the loads of its pairs in
//! ascending pair order, read through a compressed adjacency (CSR). No atomics, no scatter races:
//! the sums are bit-identical for any thread count.

use crate::kinematics::PairLoad;

/// For each particle, the pairs it belongs to, as `pair << 1 | side` (side 1 when it is j).
#[derive(Debug, Clone, Default)]
pub struct Adjacency {
    start: Vec<u32>,
    entries: Vec<u32>,
}

impl Adjacency {
    /// Adjacency of `n` particles over pairs given by `ends(k) = (i, j)`, by counting sort.
    pub fn build(n: usize, pairs: usize, ends: impl Fn(usize) -> (u32, u32)) -> Self {
        let mut start = vec![0u32; n + 1];
        for k in 0..pairs {
            let (i, j) = ends(k);
            start[i as usize + 1] += 1;
            start[j as usize + 1] += 1;
        }
        for p in 0..n {
            start[p + 1] += start[p];
        }
        let mut fill = start.clone();
        let mut entries = vec![0u32; 2 * pairs];
        for k in 0..pairs {
            let (i, j) = ends(k);
            entries[fill[i as usize] as usize] = (k as u32) << 1;
            fill[i as usize] += 1;
            entries[fill[j as usize] as usize] = (k as u32) << 1 | 1;
            fill[j as usize] += 1;
        }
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
            if e & 1 == 1 {
                f[0] += l.force_j[0];
                f[1] += l.force_j[1];
                t += l.torque_j;
            } else {
                f[0] -= l.force_j[0];
                f[1] -= l.force_j[1];
                t += l.torque_i;
            }
        }
        (f, t)
    }
}

/// Particles per parallel work item.
const CHUNK: usize = 1024;

/// Sets each particle's force (N/m) and moment (N m/m) to the sum of its loads over every
/// (adjacency, loads) set, in the order given and in ascending pair order within a set.
pub fn sum_loads(force: &mut [[f64; 2]], torque: &mut [f64], sets: &[(&Adjacency, &[PairLoad])]) {
    use rayon::prelude::*;
    force.par_chunks_mut(CHUNK).zip(torque.par_chunks_mut(CHUNK)).enumerate().for_each(|(c, (f, t))| {
        for k in 0..f.len() {
            let (mut sf, mut st) = ([0.0, 0.0], 0.0);
            for (adjacency, loads) in sets {
                let (a, b) = adjacency.sum(c * CHUNK + k, loads);
                sf[0] += a[0];
                sf[1] += a[1];
                st += b;
            }
            (f[k], t[k]) = (sf, st);
        }
    });
}
