//! Kernel neighbours: particle pairs whose centres are closer than the support 2h plus a skin, with
//! the kernel's gradient factor of each pair refreshed every fluid step. The list itself is rebuilt
//! only when a particle moved more than half the skin since the last build.

use rayon::prelude::*;

use super::kernel::gradient_factor;
use crate::gather::Adjacency;
use crate::neighbor::grid::pairs_within;

/// Pairs per parallel work item.
const CHUNK: usize = 2048;

#[derive(Debug, Clone)]
pub struct KernelPairs {
    /// Smoothing length h, m (support 2h).
    pub h: f64,
    skin: f64,
    /// Pairs (i < j) within 2h + skin at the last build.
    pub pairs: Vec<[u32; 2]>,
    pub adjacency: Adjacency,
    /// -(dW/dr)/r of each pair now, 1/m^4 (0 beyond the support).
    pub factor: Vec<f64>,
    reference: Vec<[f64; 2]>,
}

impl KernelPairs {
    /// Kernel pairs of the particles at `x` (m) for smoothing length `h` (m).
    pub fn new(h: f64, x: &[[f64; 2]]) -> Self {
        let mut k = KernelPairs {
            h,
            skin: 0.2 * h,
            pairs: Vec::new(),
            adjacency: Adjacency::default(),
            factor: Vec::new(),
            reference: Vec::new(),
        };
        k.rebuild(x);
        k.update_factors(x);
        k
    }

    fn rebuild(&mut self, x: &[[f64; 2]]) {
        let centres = vec![0.0; x.len()];
        self.pairs = pairs_within(x, &centres, 2.0 * self.h + self.skin);
        let p = &self.pairs;
        self.adjacency = Adjacency::build(x.len(), p.len(), |k| (p[k][0], p[k][1]));
        self.factor.resize(p.len(), 0.0);
        self.reference = x.to_vec();
    }

    /// Rebuilds the list if a particle moved more than half the skin, then recomputes every pair's
    /// gradient factor at the positions `x` (m).
    pub fn update(&mut self, x: &[[f64; 2]]) {
        let drift2 = x
            .par_iter()
            .zip(&self.reference)
            .map(|(a, b)| (a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2))
            .reduce(|| 0.0, f64::max);
        if 4.0 * drift2 >= self.skin * self.skin {
            self.rebuild(x);
        }
        self.update_factors(x);
    }

    fn update_factors(&mut self, x: &[[f64; 2]]) {
        let h = self.h;
        self.factor.par_chunks_mut(CHUNK).zip(self.pairs.par_chunks(CHUNK)).for_each(|(f, pairs)| {
            for (f, &[i, j]) in f.iter_mut().zip(pairs) {
                let (a, b) = (x[i as usize], x[j as usize]);
                *f = gradient_factor(((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt(), h);
            }
        });
    }

    /// The kernel neighbours j of particle `i` inside the support, with their gradient factors.
    #[inline]
    pub fn of(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.adjacency.of(i).iter().filter_map(move |&e| {
            let k = (e >> 1) as usize;
            let j = self.pairs[k][(1 - (e & 1)) as usize] as usize;
            let f = self.factor[k];
            (f > 0.0).then_some((j, f))
        })
    }
}
